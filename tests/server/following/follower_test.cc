// The follower: the locked target as the controller sees it.

#include "server/following/follower.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::following {
namespace {

absl::Time T(double s) { return absl::UnixEpoch() + absl::Seconds(s); }

// A confirmed person at range `d`, bearing `bearing`, walking at `speed`
// across the line of sight (robot at the origin facing +x, fixed = sensor).
tracking::TrackedPerson Crossing(double d, double bearing, double speed, double t) {
  tracking::TrackedPerson p;
  p.id = 1;
  p.state = tracking::PersonState::kConfirmed;
  p.vx = -speed * std::sin(bearing);
  p.vy = speed * std::cos(bearing);
  p.x = p.sensor_x = d * std::cos(bearing) + p.vx * t;
  p.y = p.sensor_y = d * std::sin(bearing) + p.vy * t;
  p.confidence = 1;
  p.legs = 2;
  return p;
}

// A target 1.3 m away at 60° walking past the robot's side neither comes
// nor goes along the line of sight: the robot turns towards it and does
// not back away. Projected onto the robot's heading instead, its speed
// (-0.87 m/s) made the damper pull the robot backwards.
TEST(FollowerTest, ATargetWalkingPastTheSideDoesNotMakeTheRobotBackAway) {
  v1::FollowingConfig cfg;
  MaterializeDefaults(&cfg);
  cfg.set_enabled_on_start(true);
  Follower f(cfg, Rigid2{});
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  f.Step(T(0), {Crossing(1.3, M_PI / 3, 1.0, 0)}, scan, 0);
  std::vector<LockEvent> events;
  ASSERT_TRUE(f.Lock(1, &events).ok());
  double min_v = 0;
  for (int i = 1; i <= 4; ++i) {
    const double t = 0.05 * i;
    const auto out = f.Step(T(t), {Crossing(1.3, M_PI / 3, 1.0, t)}, scan, 0);
    ASSERT_EQ(out.lock.state, LockState::kLocked);
    min_v = std::min(min_v, out.setpoint.linear_mps);
    EXPECT_GT(out.setpoint.angular_radps, 0) << "turns towards it";
  }
  EXPECT_GE(min_v, 0) << "never backs away";
}

// A person standing still at `x`, `y` in the LiDAR's frame.
tracking::TrackedPerson StandingAt(double x, double y) {
  tracking::TrackedPerson p = Crossing(1, 0, 0, 0);
  p.x = p.sensor_x = x;
  p.y = p.sensor_y = y;
  return p;
}

// The controller works on the base, wherever the LiDAR sits on it: a
// person 1.6 m ahead of the base is followed forwards whether the LiDAR
// sees them 0.8 m ahead of itself (mounted 0.8 m forward) or 1.6 m behind
// itself (mounted looking backwards). Taken as the base's own, the first
// would back away (0.8 m < L_s) and the second turn round.
TEST(FollowerTest, TheTargetIsFollowedOnTheBaseWhereverTheLidarSits) {
  v1::FollowingConfig cfg;
  MaterializeDefaults(&cfg);
  cfg.set_enabled_on_start(true);
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  struct Mount {
    Rigid2 sensor_on_base;
    tracking::TrackedPerson seen;
  };
  for (const Mount& m : {Mount{Rigid2{0.8, 0, 0}, StandingAt(0.8, 0)}, Mount{Rigid2{0, 0, M_PI}, StandingAt(-1.6, 0)}}) {
    Follower f(cfg, m.sensor_on_base);
    f.Step(T(0), {m.seen}, scan, m.sensor_on_base.yaw);
    std::vector<LockEvent> events;
    ASSERT_TRUE(f.Lock(1, &events).ok());
    double v = 0, max_abs_w = 0;
    for (int i = 1; i <= 6; ++i) {
      const auto out = f.Step(T(0.05 * i), {m.seen}, scan, m.sensor_on_base.yaw);
      ASSERT_EQ(out.lock.state, LockState::kLocked);
      v = out.setpoint.linear_mps;
      max_abs_w = std::max(max_abs_w, std::abs(out.setpoint.angular_radps));
    }
    EXPECT_GT(v, 0.05) << "mount x " << m.sensor_on_base.x << " yaw " << m.sensor_on_base.yaw << ": drives forwards";
    EXPECT_LT(max_abs_w, 1e-6) << "straight ahead: no turn";
  }
}

}  // namespace
}  // namespace legd::following
