// The second stage of the following controller: acceleration, speed and
// turn-rate limits, and which of them changed the command.

#include "server/following/velocity_limiter.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace legd::following {
namespace {

// Defaults: 1.5 m/s forwards, 0.3 m/s back, 1.5 m/s², 1.5 rad/s, 4 rad/s².
VelocityLimiter Limiter() { return VelocityLimiter(VelocityLimiter::Config::From({})); }

FollowTarget Ahead() { return FollowTarget{3.0, 0.0, 0.0}; }

TEST(VelocityLimiterTest, WithinEveryLimitTheCommandPasses) {
  const auto r = Limiter().Limit({0.5, 0.2}, {0.55, 0.3}, 0.05, Ahead());
  EXPECT_EQ(r.velocity.linear_mps, 0.55);
  EXPECT_EQ(r.velocity.angular_radps, 0.3);
  EXPECT_FALSE(r.limited.accel || r.limited.turn_accel || r.limited.speed || r.limited.turn_rate);
}

TEST(VelocityLimiterTest, AccelerationsAreBoundedPerStep) {
  const auto r = Limiter().Limit({0.0, 0.0}, {1.0, 1.0}, 0.1, Ahead());
  EXPECT_DOUBLE_EQ(r.velocity.linear_mps, 0.15);
  EXPECT_DOUBLE_EQ(r.velocity.angular_radps, 0.4);
  EXPECT_TRUE(r.limited.accel);
  EXPECT_TRUE(r.limited.turn_accel);
  EXPECT_FALSE(r.limited.speed || r.limited.turn_rate);
  // Braking too.
  EXPECT_DOUBLE_EQ(Limiter().Limit({1.0, 0.0}, {0.0, 0.0}, 0.1, Ahead()).velocity.linear_mps, 0.85);
}

TEST(VelocityLimiterTest, SpeedAndTurnRateLimitsHoldAtOnceAfterTheAccelerations) {
  VelocityLimiter::Config cfg = VelocityLimiter::Config::From({});
  cfg.max_linear_mps = 0.5;
  cfg.max_angular_radps = 0.2;
  // Driving at 1.5 m/s when the limit drops to 0.5: 0.5 now, not a ramp.
  const auto r = VelocityLimiter(cfg).Limit({1.5, 1.0}, {1.5, 1.0}, 0.05, Ahead());
  EXPECT_EQ(r.velocity.linear_mps, 0.5);
  EXPECT_EQ(r.velocity.angular_radps, 0.2);
  EXPECT_TRUE(r.limited.speed);
  EXPECT_TRUE(r.limited.turn_rate);
  EXPECT_FALSE(r.limited.accel);
}

TEST(VelocityLimiterTest, ReversingHasItsOwnLimit) {
  const auto r = Limiter().Limit({-0.3, 0.0}, {-1.0, 0.0}, 0.2, Ahead());
  EXPECT_EQ(r.velocity.linear_mps, -0.3);
  EXPECT_TRUE(r.limited.speed);
}

TEST(VelocityLimiterTest, AnUnseenTargetsCapHoldsBothWaysAndNaNFailsClosed) {
  FollowTarget capped = Ahead();
  capped.max_linear_mps = 0.2;
  EXPECT_EQ(Limiter().Limit({1.0, 0.0}, {1.0, 0.0}, 0.05, capped).velocity.linear_mps, 0.2);
  EXPECT_EQ(Limiter().Limit({-0.3, 0.0}, {-0.3, 0.0}, 0.05, capped).velocity.linear_mps, -0.2);
  FollowTarget nan = Ahead();
  nan.max_linear_mps = std::numeric_limits<double>::quiet_NaN();
  const auto r = Limiter().Limit({1.0, 0.5}, {1.0, 0.5}, 0.05, nan);
  EXPECT_EQ(r.velocity.linear_mps, 0);
  EXPECT_EQ(r.velocity.angular_radps, 0.5) << "turning is still allowed";
  // Without a target the configured limit is the cap.
  EXPECT_EQ(Limiter().Limit({1.5, 0.0}, {2.0, 0.0}, 0.05, std::nullopt).velocity.linear_mps, 1.5);
}

}  // namespace
}  // namespace legd::following
