// The stop zone: slowing and stopping for what the scans see, the target's
// legs, reversing only into space seen free, detours and the turn carried on.

#include "server/following/stop_zone.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "tests/server/following/step_scene.h"

namespace legd::following {
namespace {

using testing::FullCircleScan;
using testing::PostAt;

// A step's scene, with the stop zone applied to it.
struct Step : testing::StepScene {
  using StepScene::StepScene;
  StopZone::Result Apply(StopZone* zone, BaseVelocity v) {
    return zone->Apply(v, target, around, planner);
  }
};

StopZone Zone(const v1::FollowingControllerConfig& c = {}) {
  return StopZone(StopZone::Config::From(c));
}

TEST(StopZoneTest, AClearWayLeavesTheCommandAsItIs) {
  StopZone zone = Zone();
  Step step(FullCircleScan(), FollowTarget{3.0, 0.0, 0.0});
  const auto r = step.Apply(&zone, {1.0, 0.2});
  EXPECT_EQ(r.velocity.linear_mps, 1.0);
  EXPECT_EQ(r.velocity.angular_radps, 0.2);
  EXPECT_EQ(r.reason, LimitReason::kNone);
}

TEST(StopZoneTest, SlowsOnTheSameArcThenStops) {
  StopZone zone = Zone();
  // A post 0.9 m ahead: its face at 0.8 m, 0.35 m free past the 0.45 m
  // clearance, under the 0.8 m slow-down distance. No target: no detour.
  Step step(PostAt(0.9, 0.0), std::nullopt);
  const auto r = step.Apply(&zone, {1.0, 0.1});
  EXPECT_EQ(r.reason, LimitReason::kSlowDown);
  EXPECT_LT(r.velocity.linear_mps, 1.0);
  EXPECT_GT(r.velocity.linear_mps, 0);
  EXPECT_NEAR(r.velocity.angular_radps / r.velocity.linear_mps, 0.1, 1e-12) << "the same arc";
  Step close(PostAt(0.5, 0.0), std::nullopt);
  const auto s = close.Apply(&zone, {0.3, 0.0});
  EXPECT_EQ(s.reason, LimitReason::kObstacle);
  EXPECT_EQ(s.velocity.linear_mps, 0);
}

TEST(StopZoneTest, NeverDrivesIntoTheTargetsOwnLegs) {
  StopZone zone = Zone();
  auto scan = FullCircleScan();
  perception::testing::AddCircle(&scan, 0.5, 0.0, 0.06);
  Step step(std::move(scan), FollowTarget{0.5, 0.0, 0.0});
  const auto r = step.Apply(&zone, {0.2, 0.0});
  EXPECT_EQ(r.reason, LimitReason::kObstacle);
  EXPECT_EQ(r.velocity.linear_mps, 0);
}

TEST(StopZoneTest, ReversesOnlyIntoSpaceAScanSawFree) {
  StopZone zone = Zone();
  Step open(FullCircleScan(), FollowTarget{0.5, 0.0, 0.0});
  EXPECT_EQ(open.Apply(&zone, {-0.2, 0.0}).velocity.linear_mps, -0.2);
  // A LiDAR that sees only the front half: no reversing.
  Step blind(perception::testing::EmptyScan(360, -M_PI / 2, M_PI / 360),
             FollowTarget{0.5, 0.0, 0.0});
  const auto r = blind.Apply(&zone, {-0.2, 0.0});
  EXPECT_EQ(r.velocity.linear_mps, 0);
  EXPECT_EQ(r.reason, LimitReason::kObstacle);
}

TEST(StopZoneTest, SteersRoundAPostOnlyWithDetoursOn) {
  StopZone zone = Zone();
  Step step(PostAt(1.0, 0.05), FollowTarget{4.0, 0.0, 0.0});
  const auto r = step.Apply(&zone, {1.0, 0.0});
  EXPECT_EQ(r.reason, LimitReason::kDetour);
  EXPECT_NE(r.velocity.angular_radps, 0);
  v1::FollowingControllerConfig off;
  off.set_detour(false);
  StopZone plain = Zone(off);
  Step no_detour(PostAt(1.0, 0.05), FollowTarget{4.0, 0.0, 0.0}, off);
  const auto s = no_detour.Apply(&plain, {1.0, 0.0});
  EXPECT_EQ(s.reason, LimitReason::kSlowDown);
  EXPECT_EQ(s.velocity.angular_radps, 0);
}

TEST(StopZoneTest, ATurnInPlaceIsCarriedOnUntilDone) {
  // A gain of 1 /s: the turn rate is the turn still to go, under the limit.
  v1::FollowingControllerConfig c;
  c.mutable_detour_planner()->set_turn_gain_per_s(1.0);
  StopZone zone = Zone(c);
  Step step(PostAt(0.25, -0.3), FollowTarget{2.0, 0.5, 0.0}, c);
  const auto first = step.Apply(&zone, {0.1, 0.0});
  ASSERT_EQ(first.reason, LimitReason::kDetour);
  ASSERT_EQ(first.velocity.linear_mps, 0);
  const double turn = first.velocity.angular_radps;
  ASSERT_GT(turn, 0.2);
  ASSERT_LT(turn, 1.5);
  // 0.1 rad turned: the same turn goes on, not planned again.
  zone.BeginStep(0.1, true);
  const auto second = step.Apply(&zone, {0.1, 0.0});
  EXPECT_EQ(second.reason, LimitReason::kDetour);
  EXPECT_NEAR(second.velocity.angular_radps, turn - 0.1, 1e-12);
  // Turned past it: done, and planned afresh.
  zone.BeginStep(turn, true);
  const auto third = step.Apply(&zone, {0.1, 0.0});
  EXPECT_NEAR(third.velocity.angular_radps, turn, 1e-12) << "a new plan from the same place";
  // A step without a target ends the turn: the next with one plans afresh.
  zone.BeginStep(0.1, true);
  ASSERT_NEAR(step.Apply(&zone, {0.1, 0.0}).velocity.angular_radps, turn - 0.1, 1e-12);
  zone.BeginStep(0.0, false);
  EXPECT_NEAR(step.Apply(&zone, {0.1, 0.0}).velocity.angular_radps, turn, 1e-12);
  // Without a target, no detour is planned.
  Step lost(PostAt(0.25, -0.3), std::nullopt, c);
  const auto r = lost.Apply(&zone, {0.1, 0.0});
  EXPECT_EQ(r.reason, LimitReason::kObstacle);
  EXPECT_EQ(r.velocity.angular_radps, 0);
}

}  // namespace
}  // namespace legd::following
