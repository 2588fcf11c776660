// Each limit of the following controller, the stop zone, and the setpoint
// guard's expiry.

#include "server/following/following_controller.h"

#include <cmath>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::following {
namespace {

v1::FollowingControllerConfig Defaults() {
  v1::FollowingControllerConfig c;
  MaterializeDefaults(&c);
  return c;
}

LaserScan EmptyScan() { return perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360); }

// A wall across the robot's path at x = distance.
LaserScan WallAhead(double distance) {
  auto s = EmptyScan();
  for (int i = 0; i < 360; ++i) {
    const double a = s.angle_min_rad + i * s.angle_increment_rad;
    if (std::cos(a) > 0.2) s.ranges_m[i] = static_cast<float>(distance / std::cos(a));
  }
  return s;
}

absl::Time T(double s) { return absl::UnixEpoch() + absl::Seconds(s); }

// 3 s (t = 0 ... 2.95) towards a target 5 m ahead on an empty scan: the
// controller leaves it at full speed.
void RunUpToFullSpeed(FollowingController* c) {
  for (int i = 0; i < 60; ++i) c->Update(T(i * 0.05), FollowTarget{5.0, 0.0, 0.0}, EmptyScan());
}

// A target the lock only predicts (OCCLUDED) has no legs to leave out of
// the stop zone: a post where it is predicted brakes the robot, where the
// legs of a seen target would not. And its speed cap holds.
TEST(FollowingControllerTest, AnUnseenTargetsPlaceCountsInTheStopZoneAndItsCapHolds) {
  auto post = EmptyScan();
  perception::testing::AddCircle(&post, 1.0, 0.0, 0.1);
  FollowTarget seen{1.0, 0.0, 0.0};
  FollowTarget unseen = seen;
  unseen.seen = false;
  FollowingController a(Defaults()), b(Defaults());
  RunUpToFullSpeed(&a);
  RunUpToFullSpeed(&b);
  const auto s_seen = a.Update(T(3.0), seen, post);
  const auto s_unseen = b.Update(T(3.0), unseen, post);
  EXPECT_GT(s_seen.linear_mps, 1.3) << "its own legs: braking at the acceleration limit only";
  // 0.9 m to the post's face, 0.45 m of footprint and margin: 0.45 m free.
  EXPECT_LT(s_unseen.linear_mps, 0.9);
  EXPECT_EQ(s_unseen.limit_reason, LimitReason::kSlowDown);
  FollowingController c(Defaults());
  FollowTarget far{5.0, 0.0, 0.0};
  far.seen = false;
  far.max_linear_mps = 0.4;
  VelocitySetpoint s;
  for (int i = 0; i < 60; ++i) s = c.Update(T(i * 0.05), far, EmptyScan());
  EXPECT_DOUBLE_EQ(s.linear_mps, 0.4);
  EXPECT_EQ(s.limit_reason, LimitReason::kSpeedLimit);
}

TEST(FollowingControllerTest, HoldsStillAtTheSafeDistanceStraightAhead) {
  FollowingController c(Defaults());
  VelocitySetpoint s;
  for (int i = 0; i < 100; ++i) s = c.Update(T(i * 0.05), FollowTarget{1.0, 0.0, 0.0}, EmptyScan());
  EXPECT_NEAR(s.linear_mps, 0, 1e-9);
  EXPECT_NEAR(s.angular_radps, 0, 1e-9);
  EXPECT_EQ(s.limit_reason, LimitReason::kNone);
}

TEST(FollowingControllerTest, ApproachesAFarTargetWithinTheAccelerationAndSpeedLimits) {
  const auto cfg = Defaults();
  FollowingController c(cfg);
  double v = 0;
  bool saw_accel = false, saw_speed = false;
  for (int i = 0; i < 100; ++i) {
    const auto s = c.Update(T(i * 0.05), FollowTarget{5.0, 0.0, 0.0}, EmptyScan());
    EXPECT_LE(s.linear_mps - v, cfg.max_linear_accel_mps2() * 0.05 + 1e-9) << i;
    EXPECT_LE(s.linear_mps, cfg.max_linear_mps() + 1e-9);
    saw_accel |= s.limit_reason == LimitReason::kAccelLimit;
    saw_speed |= s.limit_reason == LimitReason::kSpeedLimit;
    EXPECT_NEAR(s.left_wheel_mps, s.right_wheel_mps, 1e-9);  // straight ahead
    v = s.linear_mps;
  }
  EXPECT_TRUE(saw_accel);
  EXPECT_TRUE(saw_speed);
  EXPECT_NEAR(v, cfg.max_linear_mps(), 1e-9);
}

TEST(FollowingControllerTest, BacksOffNoFasterThanTheReverseLimit) {
  const auto cfg = Defaults();
  FollowingController c(cfg);
  VelocitySetpoint s;
  for (int i = 0; i < 100; ++i) s = c.Update(T(i * 0.05), FollowTarget{0.4, 0.0, 0.0}, EmptyScan());
  EXPECT_NEAR(s.linear_mps, -cfg.max_reverse_mps(), 1e-9);
  EXPECT_EQ(s.limit_reason, LimitReason::kSpeedLimit);
}

TEST(FollowingControllerTest, TurnsTowardsTheTargetWithinTheTurnLimits) {
  const auto cfg = Defaults();
  FollowingController c(cfg);
  double w = 0;
  bool limited = false;
  for (int i = 0; i < 40; ++i) {
    const auto s = c.Update(T(i * 0.05), FollowTarget{0.0, 1.0, 0.0}, EmptyScan());  // 90° left
    EXPECT_GT(s.angular_radps, -1e-9);
    EXPECT_LE(std::abs(s.angular_radps), cfg.max_angular_radps() + 1e-9);
    EXPECT_LE(std::abs(s.angular_radps - w), cfg.max_angular_accel_radps2() * 0.05 + 1e-9);
    limited |= s.limit_reason == LimitReason::kTurnLimit;
    // Wheel speeds: v ∓ ω·W/2.
    EXPECT_NEAR(s.right_wheel_mps - s.left_wheel_mps, s.angular_radps * cfg.track_width_m(), 1e-9);
    w = s.angular_radps;
  }
  EXPECT_TRUE(limited);
  EXPECT_GT(w, 0.5);
}

TEST(FollowingControllerTest, SlowsForAndStopsAtAnObstacleButNotForTheTargetsLegs) {
  const auto cfg = Defaults();
  // Full speed first, towards a target 5 m ahead.
  FollowingController c(cfg);
  RunUpToFullSpeed(&c);
  // A wall 1.0 m ahead: inside slow-down range (radius 0.3 + margin 0.15 + 0.8).
  auto s = c.Update(T(3.0), FollowTarget{5.0, 0.0, 0.0}, WallAhead(1.0));
  EXPECT_EQ(s.limit_reason, LimitReason::kSlowDown);
  EXPECT_LT(s.linear_mps, cfg.max_linear_mps());
  // 0.4 m ahead: inside the stop margin.
  s = c.Update(T(3.05), FollowTarget{5.0, 0.0, 0.0}, WallAhead(0.4));
  EXPECT_EQ(s.limit_reason, LimitReason::kObstacle);
  EXPECT_EQ(s.linear_mps, 0);
  // The target's own legs in the corridor do not stop the robot.
  FollowingController d(cfg);
  for (int i = 0; i < 60; ++i)
    s = d.Update(T(i * 0.05), FollowTarget{1.3, 0.0, 0.0}, WallAhead(1.3));
  EXPECT_NE(s.limit_reason, LimitReason::kObstacle);
  EXPECT_GT(s.linear_mps, 0);
  EXPECT_TRUE(std::isinf(d.FreeDistanceAhead(WallAhead(5), FollowTarget{5.0, 0.0, 0.0})) ||
              d.FreeDistanceAhead(WallAhead(5), FollowTarget{5.0, 0.0, 0.0}) > 4);
}

// Returns at world points, seen from a robot at (rx, ry, yaw) (1° beams,
// the nearest return per beam).
LaserScan ScanFrom(double rx, double ry, double yaw,
                   const std::vector<std::pair<double, double>>& world) {
  auto s = EmptyScan();
  for (auto [wx, wy] : world) {
    const double dx = wx - rx, dy = wy - ry;
    const double x = std::cos(yaw) * dx + std::sin(yaw) * dy,
                 y = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    const int beam = static_cast<int>(std::lround((std::atan2(y, x) - s.angle_min_rad) /
                                                  s.angle_increment_rad)) %
                     360;
    const float r = static_cast<float>(std::hypot(x, y));
    if (!(s.ranges_m[beam] <= r)) s.ranges_m[beam] = r;
  }
  return s;
}

// A post (a 5 cm circle) at (x, y).
std::vector<std::pair<double, double>> Post(double x, double y) {
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i < 24; ++i)
    pts.emplace_back(x + 0.025 * std::cos(i * M_PI / 12), y + 0.025 * std::sin(i * M_PI / 12));
  return pts;
}

struct Drive {
  double x = 0, y = 0, yaw = 0;
  double closest_m = 1e9;  // to the nearest obstacle point
  bool saw_detour = false;
  double first_turn_x = -1;  // where it first turned (|w| > 0.05 rad/s)
};

// `steps` scans of 50 ms towards a target standing at (tx, 0) among
// `world` points, the robot's pose integrated from its setpoints.
Drive DriveAmong(const v1::FollowingControllerConfig& cfg, double tx,
                 const std::vector<std::pair<double, double>>& world, int steps, double yaw0 = 0) {
  FollowingController c(cfg);
  Drive d;
  d.yaw = yaw0;
  for (int i = 0; i < steps; ++i) {
    const double dx = tx - d.x, dy = 0 - d.y;
    const FollowTarget target{std::cos(d.yaw) * dx + std::sin(d.yaw) * dy,
                              -std::sin(d.yaw) * dx + std::cos(d.yaw) * dy, 0.0};
    const auto s = c.Update(T(i * 0.05), target, ScanFrom(d.x, d.y, d.yaw, world));
    d.saw_detour |= s.limit_reason == LimitReason::kDetour;
    if (d.first_turn_x < 0 && std::abs(s.angular_radps) > 0.05) d.first_turn_x = d.x;
    d.x += s.linear_mps * std::cos(d.yaw) * 0.05;
    d.y += s.linear_mps * std::sin(d.yaw) * 0.05;
    d.yaw += s.angular_radps * 0.05;
    for (auto [wx, wy] : world) d.closest_m = std::min(d.closest_m, std::hypot(d.x - wx, d.y - wy));
  }
  return d;
}

// The same with one post at (px, py) in the way.
Drive DriveTowards(const v1::FollowingControllerConfig& cfg, double tx, double px, double py,
                   int steps) {
  return DriveAmong(cfg, tx, Post(px, py), steps);
}

TEST(FollowingControllerTest, SteersAroundAPostInItsPathAndKeepsItsClearance) {
  const auto cfg = Defaults();
  const double clearance = cfg.footprint_radius_m() + cfg.stop_margin_m();
  for (const bool detour : {true, false}) {
    auto c_cfg = cfg;
    c_cfg.set_detour(detour);
    // The robot drives towards a target that stands 5 m ahead, a post in between.
    const Drive d = DriveTowards(c_cfg, 5.0, 2.0, 0.05, 200);
    EXPECT_GE(d.closest_m, clearance - 0.02) << "detour " << detour;
    if (detour) {
      EXPECT_TRUE(d.saw_detour);
      EXPECT_NEAR(std::hypot(5 - d.x, d.y), cfg.safe_distance_m(), 0.25)
          << "got past the post to its place";
    } else {
      EXPECT_LT(d.x, 2.0 - clearance + 0.02) << "without detours it waits before the post";
    }
  }
}

// Stopped just outside the clearance of a post dead ahead, the target far
// beyond it: every arc forward is blocked at once, so only a large turn in
// place frees a way. Judged by the straight-line distance over one second,
// a 75° turn leaves almost no time to drive and loses to waiting — the
// robot waited there until the target walked elsewhere. Judged by the path
// distance round the post, turning is progress.
TEST(FollowingControllerTest, GoesRoundAPostItStoppedRightInFrontOf) {
  const auto cfg = Defaults();
  const double clearance = cfg.footprint_radius_m() + cfg.stop_margin_m();
  const double post_x = clearance + 0.025 + 0.02;
  const Drive d = DriveTowards(cfg, post_x + 4.0, post_x, 0.0, 200);
  EXPECT_TRUE(d.saw_detour);
  EXPECT_GE(d.closest_m, clearance - 0.02);
  EXPECT_GT(d.x, post_x + 1.0) << "got past the post";
  EXPECT_NEAR(std::hypot(post_x + 4.0 - d.x, d.y), cfg.safe_distance_m(), 0.3)
      << "and to its place";
}

// A post just off the straight line to the target's place, 1.2 m ahead:
// the model aims along the shortest way round it from the start, instead
// of driving at it until the stop zone turns the robot away (in the room
// the model and the detours then took turns, seconds at a time, behind a
// table leg). Without that the first turn came at x = 0.29 m.
TEST(FollowingControllerTest, AimsRoundAPostOnTheWayFromTheStart) {
  const auto cfg = Defaults();
  const double clearance = cfg.footprint_radius_m() + cfg.stop_margin_m();
  const Drive d = DriveTowards(cfg, 4.0, 1.2, 0.1, 200);
  EXPECT_GE(d.first_turn_x, 0);
  EXPECT_LT(d.first_turn_x, 0.1) << "turned while the post was still over 1 m ahead";
  EXPECT_GE(d.closest_m, clearance - 0.02);
  EXPECT_NEAR(std::hypot(4.0 - d.x, d.y), cfg.safe_distance_m(), 0.25) << "got to its place";
}

// Facing 59° right of a target 1.8 m away, a post 0.5 m ahead-left
// between them (messy_indoor seed 22 at 35 s, with a table leg): the short
// way round the post is on its far side, a turn of about 100°. With the
// turn's time counted against the 1 s horizon no such turn could win; the
// robot crept at the post at a few cm/s for 8 s while the target walked
// 4 m away, and here it stays in front of the post (x < 0.1 m).
TEST(FollowingControllerTest, TurnsFarEnoughToGoRoundAPostOnItsFarSide) {
  const auto cfg = Defaults();
  const double clearance = cfg.footprint_radius_m() + cfg.stop_margin_m();
  const double yaw0 = -59 * M_PI / 180;
  // (0.4, 0.35) in the robot's frame.
  const double px = 0.4 * std::cos(yaw0) - 0.35 * std::sin(yaw0),
               py = 0.4 * std::sin(yaw0) + 0.35 * std::cos(yaw0);
  const Drive d = DriveAmong(cfg, 1.8, Post(px, py), 100, yaw0);
  EXPECT_TRUE(d.saw_detour);
  EXPECT_GE(d.closest_m, clearance - 0.02);
  EXPECT_LT(std::hypot(1.8 - d.x, d.y), cfg.safe_distance_m() + 0.3)
      << "got to its place within 5 s";
}

TEST(FollowingControllerTest, TurnsInPlaceAwayFromAPostItCannotDriveFrom) {
  const auto cfg = Defaults();
  FollowingController c(cfg);
  // A post front-right within the clearance, the target ahead, a little
  // left: every way forward brings the post closer; turning left by 45°
  // frees the way.
  const auto scan = ScanFrom(0, 0, 0, Post(0.25, -0.3));
  VelocitySetpoint s;
  for (int i = 0; i < 10; ++i) s = c.Update(T(i * 0.05), FollowTarget{2.0, 0.5, 0.0}, scan);
  EXPECT_EQ(s.limit_reason, LimitReason::kDetour);
  EXPECT_EQ(s.linear_mps, 0);
  EXPECT_GT(s.angular_radps, 0);
}

// A turn in place under way is carried on through a config change (the
// next step turns by what is left, not a fresh plan), and Stop forgets it.
TEST(FollowingControllerTest, ATurnInPlaceSurvivesSetConfigAndStopForgetsIt) {
  auto cfg = Defaults();
  cfg.mutable_detour_planner()->set_turn_gain_per_s(1.0);  // ω = the turn left
  const auto scan = ScanFrom(0, 0, 0, Post(0.25, -0.3));
  const FollowTarget target{2.0, 0.5, 0.0};
  FollowingController c(cfg);
  c.Update(T(0), target, scan);
  const auto first = c.Update(T(0.05), target, scan);
  ASSERT_EQ(first.limit_reason, LimitReason::kDetour);
  const double turn = first.angular_radps;  // a fresh plan's: the whole turn
  ASSERT_GT(turn, 0.2);
  auto changed = cfg;
  changed.set_max_linear_mps(1.2);
  c.set_config(changed);
  const auto second = c.Update(T(0.1), target, scan);
  EXPECT_NEAR(second.angular_radps, turn - turn * 0.05, 1e-12) << "carried on";
  c.Stop(T(0.15), LimitReason::kDisabled);
  const auto after = c.Update(T(0.2), target, scan);
  EXPECT_NEAR(after.angular_radps, turn, 1e-12) << "planned afresh";
}

TEST(FollowingControllerTest, BacksOffOnlyIntoSpaceItSawFree) {
  const auto cfg = Defaults();
  // The target too close ahead, a wall 0.4 m behind: no reversing.
  std::vector<std::pair<double, double>> wall;
  for (int i = -20; i <= 20; ++i) wall.emplace_back(-0.4, i * 0.05);
  FollowingController c(cfg);
  VelocitySetpoint s;
  for (int i = 0; i < 40; ++i)
    s = c.Update(T(i * 0.05), FollowTarget{0.4, 0.0, 0.0}, ScanFrom(0, 0, 0, wall));
  EXPECT_EQ(s.linear_mps, 0);
  EXPECT_EQ(s.limit_reason, LimitReason::kObstacle);
  // A scanner that does not see behind the robot: no reversing either.
  auto front = EmptyScan();
  front.angle_min_rad = -M_PI / 2;
  front.ranges_m.assign(181, INFINITY);
  FollowingController d(cfg);
  for (int i = 0; i < 40; ++i) s = d.Update(T(i * 0.05), FollowTarget{0.4, 0.0, 0.0}, front);
  EXPECT_EQ(s.linear_mps, 0);
  EXPECT_EQ(s.limit_reason, LimitReason::kObstacle);
}

TEST(FollowingControllerTest, NeverDrivesIntoTheTargetsOwnLegs) {
  const auto cfg = Defaults();
  FollowingController c(cfg);
  RunUpToFullSpeed(&c);
  // The target stepped right in front of the robot at full speed.
  const auto legs = ScanFrom(0, 0, 0, {{0.4, 0.08}, {0.4, -0.08}});
  const auto s = c.Update(T(3.0), FollowTarget{0.4, 0.0, 0.0}, legs);
  EXPECT_EQ(s.linear_mps, 0);
  EXPECT_EQ(s.limit_reason, LimitReason::kObstacle);
}

TEST(FollowingControllerTest, WithoutATargetItRampsDownAndStopIsImmediate) {
  const auto cfg = Defaults();
  FollowingController c(cfg);
  RunUpToFullSpeed(&c);
  auto s = c.Update(T(3.0), std::nullopt, EmptyScan());
  EXPECT_EQ(s.limit_reason, LimitReason::kNoTarget);
  EXPECT_NEAR(s.linear_mps, cfg.max_linear_mps() - cfg.max_linear_accel_mps2() * 0.05, 1e-9);
  for (int i = 1; i < 40; ++i) s = c.Update(T(3.0 + i * 0.05), std::nullopt, EmptyScan());
  EXPECT_NEAR(s.linear_mps, 0, 1e-9);
  for (int i = 0; i < 60; ++i) c.Update(T(10 + i * 0.05), FollowTarget{5.0, 0.0, 0.0}, EmptyScan());
  s = c.Stop(T(20), LimitReason::kEmergencyStop);
  EXPECT_EQ(s.linear_mps, 0);
  EXPECT_EQ(s.left_wheel_mps, 0);
  EXPECT_EQ(s.limit_reason, LimitReason::kEmergencyStop);
}

// set_config reaches every stage from the next step on; the velocity
// stays (a lower speed limit holds at once).
TEST(FollowingControllerTest, ANewConfigReachesEveryStageAndTheVelocityStays) {
  FollowingController c(Defaults());
  RunUpToFullSpeed(&c);
  auto slower = Defaults();
  slower.set_max_linear_mps(0.5);
  slower.set_detour(false);
  c.set_config(slower);
  const auto s = c.Update(T(3.0), FollowTarget{5.0, 0.0, 0.0}, EmptyScan());
  EXPECT_EQ(s.linear_mps, 0.5);
  EXPECT_EQ(s.limit_reason, LimitReason::kSpeedLimit);
  // No detour round a post now: it slows on its arc.
  auto post = EmptyScan();
  perception::testing::AddCircle(&post, 1.0, 0.05, 0.1);
  const auto p = c.Update(T(3.05), FollowTarget{5.0, 0.0, 0.0}, post);
  EXPECT_EQ(p.limit_reason, LimitReason::kSlowDown);
  // And the detour search's own config: with detours back on, the default
  // search steers round the post; one held to arcs no tighter than
  // 0.3 /m finds none worth it and slows.
  FollowingController d = c;
  auto detours = slower;
  detours.set_detour(true);
  d.set_config(detours);
  EXPECT_EQ(d.Update(T(3.1), FollowTarget{5.0, 0.0, 0.0}, post).limit_reason, LimitReason::kDetour);
  auto gentle = detours;
  gentle.mutable_detour_planner()->set_max_curvature_per_m(0.3);
  c.set_config(gentle);
  EXPECT_EQ(c.Update(T(3.1), FollowTarget{5.0, 0.0, 0.0}, post).limit_reason,
            LimitReason::kSlowDown);
}

}  // namespace
}  // namespace legd::following
