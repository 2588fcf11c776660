// The one place a following step's limit reason is decided.

#include "server/following/limit_reason.h"

#include <set>
#include <string>

#include "gtest/gtest.h"

namespace legd::following {
namespace {

LimiterOutcome All() { return {true, true, true, true}; }

TEST(LimitReasonTest, TheStopZonesVerdictOutranksEverything) {
  for (const LimitReason zone :
       {LimitReason::kSlowDown, LimitReason::kObstacle, LimitReason::kDetour}) {
    EXPECT_EQ(DecideLimitReason(true, All(), zone), zone);
    EXPECT_EQ(DecideLimitReason(false, All(), zone), zone) << "also while coming to a stop";
  }
}

TEST(LimitReasonTest, WithoutATargetTheLimitsDoNotName) {
  EXPECT_EQ(DecideLimitReason(false, All(), LimitReason::kNone), LimitReason::kNoTarget);
  EXPECT_EQ(DecideLimitReason(false, {}, LimitReason::kNone), LimitReason::kNoTarget);
}

TEST(LimitReasonTest, TheLimitAppliedLastWins) {
  EXPECT_EQ(DecideLimitReason(true, {}, LimitReason::kNone), LimitReason::kNone);
  EXPECT_EQ(DecideLimitReason(true, All(), LimitReason::kNone), LimitReason::kTurnLimit);
  LimiterOutcome o = All();
  o.turn_rate = false;
  EXPECT_EQ(DecideLimitReason(true, o, LimitReason::kNone), LimitReason::kSpeedLimit);
  o.speed = false;
  EXPECT_EQ(DecideLimitReason(true, o, LimitReason::kNone), LimitReason::kAccelLimit);
  o.accel = false;
  EXPECT_EQ(DecideLimitReason(true, o, LimitReason::kNone), LimitReason::kTurnLimit);
}

TEST(LimitReasonTest, EveryReasonHasItsOwnName) {
  std::set<std::string> names;
  for (int r = static_cast<int>(LimitReason::kNone);
       r <= static_cast<int>(LimitReason::kInvalidSetpoint); ++r) {
    const std::string name = LimitReasonName(static_cast<LimitReason>(r));
    EXPECT_NE(name, "?");
    EXPECT_TRUE(names.insert(name).second) << name;
  }
}

}  // namespace
}  // namespace legd::following
