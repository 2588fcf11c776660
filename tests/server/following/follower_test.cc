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
  f.Step(T(0), {Crossing(1.3, M_PI / 3, 1.0, 0)}, scan, Rigid2{});
  std::vector<LockEvent> events;
  ASSERT_TRUE(f.Lock(1, &events).ok());
  double min_v = 0;
  for (int i = 1; i <= 4; ++i) {
    const double t = 0.05 * i;
    const auto out = f.Step(T(t), {Crossing(1.3, M_PI / 3, 1.0, t)}, scan, Rigid2{});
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

// Daemon.UpdateConfig: new limits take hold at the next step while the lock
// and its target stay.
TEST(FollowerTest, NewLimitsTakeHoldAtTheNextStepAndTheLockStays) {
  v1::FollowingConfig cfg;
  MaterializeDefaults(&cfg);
  cfg.set_enabled_on_start(true);
  Follower f(cfg, Rigid2{});
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  const tracking::TrackedPerson far = StandingAt(4.0, 0.0);  // well beyond the safe distance
  f.Step(T(0), {far}, scan, Rigid2{});
  std::vector<LockEvent> events;
  ASSERT_TRUE(f.Lock(far.id, &events).ok());
  double v = 0;
  for (int i = 1; i <= 60; ++i) v = f.Step(T(0.05 * i), {far}, scan, Rigid2{}).setpoint.linear_mps;
  ASSERT_GT(v, 0.35) << "drives towards the target";
  v1::FollowingConfig slower = cfg;
  slower.mutable_controller()->set_max_linear_mps(0.3);
  f.set_config(slower);
  const auto out = f.Step(T(3.05), {far}, scan, Rigid2{});
  EXPECT_EQ(out.lock.state, LockState::kLocked);
  EXPECT_EQ(out.lock.track_id, far.id);
  EXPECT_TRUE(out.events.empty()) << "the update itself is no lock event";
  EXPECT_LE(out.setpoint.linear_mps, 0.3 + 1e-9);
  EXPECT_GT(out.setpoint.linear_mps, 0) << "keeps going, within the new limit";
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
  for (const Mount& m : {Mount{Rigid2{0.8, 0, 0}, StandingAt(0.8, 0)},
                         Mount{Rigid2{0, 0, M_PI}, StandingAt(-1.6, 0)}}) {
    Follower f(cfg, m.sensor_on_base);
    f.Step(T(0), {m.seen}, scan, Rigid2{0, 0, m.sensor_on_base.yaw});
    std::vector<LockEvent> events;
    ASSERT_TRUE(f.Lock(1, &events).ok());
    double v = 0, max_abs_w = 0;
    for (int i = 1; i <= 6; ++i) {
      const auto out = f.Step(T(0.05 * i), {m.seen}, scan, Rigid2{0, 0, m.sensor_on_base.yaw});
      ASSERT_EQ(out.lock.state, LockState::kLocked);
      v = out.setpoint.linear_mps;
      max_abs_w = std::max(max_abs_w, std::abs(out.setpoint.angular_radps));
    }
    EXPECT_GT(v, 0.05) << "mount x " << m.sensor_on_base.x << " yaw " << m.sensor_on_base.yaw
                       << ": drives forwards";
    EXPECT_LT(max_abs_w, 1e-6) << "straight ahead: no turn";
  }
}

}  // namespace
}  // namespace legd::following

namespace legd::following {
namespace {

// A target walking straight ahead away from the robot at 0.8 m/s, 2 m off
// at t = 0 (fixed = sensor frame, the robot at the origin).
tracking::TrackedPerson WalkingAway(double t) {
  tracking::TrackedPerson p;
  p.id = 1;
  p.state = tracking::PersonState::kConfirmed;
  p.updated = true;
  p.vx = 0.8;
  p.x = p.sensor_x = 2.0 + 0.8 * t;
  p.confidence = 1;
  p.legs = 2;
  p.legs_seen = 2;
  p.leg_width_m = 0.11;
  p.leg_spacing_m = 0.35;
  return p;
}

struct HiddenRun {
  std::vector<double> speeds;                         // while OCCLUDED, one per step
  std::vector<double> search_linear, search_angular;  // while SEARCHING
  LimitReason last_reason = LimitReason::kNone;
  LockState last_state = LockState::kUnlocked;
};

// Locked for 3 s (its signature learnt), then the target vanishes for 17 s;
// the robot stays put in the world (its pose is the origin throughout, or
// unknown).
HiddenRun HideTheTarget(v1::FollowingConfig cfg, const std::optional<Rigid2>& pose,
                        const LaserScan& scan) {
  cfg.set_enabled_on_start(true);
  Follower f(cfg, Rigid2{});
  HiddenRun run;
  f.Step(T(0), {WalkingAway(0)}, scan, pose);
  std::vector<LockEvent> events;
  EXPECT_TRUE(f.Lock(1, &events).ok());
  for (int i = 1; i <= 60; ++i) f.Step(T(0.05 * i), {WalkingAway(0.05 * i)}, scan, pose);
  for (int i = 61; i <= 400; ++i) {
    const auto out = f.Step(T(0.05 * i), {}, scan, pose);
    if (out.lock.state == LockState::kOccluded) run.speeds.push_back(out.setpoint.linear_mps);
    if (out.lock.state == LockState::kSearching) {
      run.search_linear.push_back(out.setpoint.linear_mps);
      run.search_angular.push_back(out.setpoint.angular_radps);
    }
    run.last_reason = out.setpoint.limit_reason;
    run.last_state = out.lock.state;
  }
  return run;
}

v1::FollowingConfig FollowingDefaults() {
  v1::FollowingConfig cfg;
  MaterializeDefaults(&cfg);
  return cfg;
}

TEST(FollowerPredictionTest, AnOccludedTargetIsFollowedTowardsItsPredictionEverSlower) {
  auto cfg = FollowingDefaults();
  cfg.set_follow_prediction(true);
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  const HiddenRun run = HideTheTarget(cfg, Rigid2{}, scan);
  const size_t n = run.speeds.size();
  ASSERT_GT(n, 50u);
  EXPECT_GT(*std::max_element(run.speeds.begin(), run.speeds.begin() + n / 2), 0.3)
      << "drives on after the target";
  // Never faster than the cap, which falls to zero at the timeout.
  const double timeout = cfg.lock().occluded_timeout_s();
  for (size_t i = 0; i < n; ++i) {
    const double occluded_s = 0.05 * static_cast<double>(i);
    EXPECT_LE(run.speeds[i],
              cfg.controller().max_linear_mps() * std::max(0.0, 1 - occluded_s / timeout) + 1e-9)
        << i;
  }
  EXPECT_LT(run.speeds.back(), 0.1);
  // Then the search: 10 s standing (the target was straight ahead: no turn).
  EXPECT_NEAR(0.05 * static_cast<double>(run.search_linear.size()), cfg.lock().search_timeout_s(),
              0.06);
  for (double v : run.search_linear) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(run.last_state, LockState::kLost);
  EXPECT_EQ(run.last_reason, LimitReason::kNoTarget) << "lost: a stop";
}

// The target walked off to the robot's left and vanished there: the search
// turns the robot towards it on the spot, never driving.
TEST(FollowerPredictionTest, TheSearchTurnsTowardsWhereTheTargetWasLastExpected) {
  auto cfg = FollowingDefaults();
  cfg.set_enabled_on_start(true);
  Follower f(cfg, Rigid2{});
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  const auto left = [](double t) {
    tracking::TrackedPerson p = WalkingAway(0);
    p.vx = 0;
    p.vy = 0.8;
    p.x = p.sensor_x = 1.0;
    p.y = p.sensor_y = 0.8 * t;
    return p;
  };
  f.Step(T(0), {left(0)}, scan, Rigid2{});
  std::vector<LockEvent> events;
  ASSERT_TRUE(f.Lock(1, &events).ok());
  for (int i = 1; i <= 60; ++i) f.Step(T(0.05 * i), {left(0.05 * i)}, scan, Rigid2{});
  // Unseen from 3 s: OCCLUDED (driving at most as the prediction allows:
  // the robot's place is not moved here), then SEARCHING.
  double turned_left = 1e9;
  int searching = 0;
  for (int i = 61; i <= 240; ++i) {
    const auto out = f.Step(T(0.05 * i), {}, scan, Rigid2{});
    for (const auto& e : out.events) events.push_back(e);
    if (out.lock.state != LockState::kSearching) continue;
    ++searching;
    EXPECT_EQ(out.setpoint.linear_mps, 0.0);
    EXPECT_NE(out.setpoint.limit_reason, LimitReason::kNoTarget);
    // After a second of the search (a stop would have ramped the turn out
    // by then), still turning left: the place stays to its left, as the
    // robot here does not move.
    if (searching > 20) turned_left = std::min(turned_left, out.setpoint.angular_radps);
  }
  EXPECT_GT(searching, 50);
  EXPECT_GT(turned_left, 0.3) << "turns left, towards the target's last expected place";
  bool announced = false;
  for (const auto& e : events) announced |= e.kind == LockEvent::Kind::kSearching;
  EXPECT_TRUE(announced);
}

TEST(FollowerPredictionTest, AfterAnEStopTheRobotWaitsToSeeTheTargetBeforeDrivingForIt) {
  auto cfg = FollowingDefaults();
  cfg.set_follow_prediction(true);
  cfg.set_enabled_on_start(true);
  Follower f(cfg, Rigid2{});
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  f.Step(T(0), {WalkingAway(0)}, scan, Rigid2{});
  std::vector<LockEvent> events;
  ASSERT_TRUE(f.Lock(1, &events).ok());
  for (int i = 1; i <= 20; ++i) f.Step(T(0.05 * i), {WalkingAway(0.05 * i)}, scan, Rigid2{});
  // Hidden, and an e-stop comes and goes: the robot stays put for the
  // unseen target, and drives again once it is seen.
  f.Hold(LimitReason::kEmergencyStop);
  f.Step(T(1.05), {}, scan, Rigid2{});
  f.Hold(std::nullopt);
  f.RestartFromRest();
  for (int i = 22; i <= 40; ++i) {
    const auto out = f.Step(T(0.05 * i), {}, scan, Rigid2{});
    ASSERT_EQ(out.lock.state, LockState::kOccluded);
    EXPECT_EQ(out.setpoint.linear_mps, 0.0) << i;
  }
  double v = 0;
  for (int i = 41; i <= 60; ++i)
    v = f.Step(T(0.05 * i), {WalkingAway(0.05 * i)}, scan, Rigid2{}).setpoint.linear_mps;
  EXPECT_GT(v, 0.1);
}

TEST(FollowerPredictionTest, WithoutOdometryOrWhenOffTheRobotStopsWhileTheTargetIsUnseen) {
  const auto scan = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  for (const bool with_pose : {false, true}) {
    auto cfg = FollowingDefaults();
    cfg.set_follow_prediction(!with_pose);  // on without a pose; off (the default) with one
    const HiddenRun run =
        HideTheTarget(cfg, with_pose ? std::optional<Rigid2>(Rigid2{}) : std::nullopt, scan);
    ASSERT_GT(run.speeds.size(), 50u);
    // Decelerating from the locked speed within the limits, then zero.
    EXPECT_EQ(run.speeds[40], 0.0) << (with_pose ? "follow_prediction off" : "no odometry");
  }
}

}  // namespace
}  // namespace legd::following
