// What a following step sees: the swept path with and without the target's
// legs, the navigation field, and the stop zone's speed cap.

#include "server/following/surroundings.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "tests/server/following/step_scene.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::following {
namespace {

using perception::testing::AddCircle;
using testing::FullCircleScan;

Surroundings::Config Defaults() { return Surroundings::Config::From({}); }

TEST(SurroundingsTest, ConfigComesFromTheControllersFootprintSlowDownAndHorizon) {
  v1::FollowingControllerConfig c;
  c.set_footprint_radius_m(0.4);
  c.set_stop_margin_m(0.1);
  c.set_slow_down_distance_m(1.0);
  c.set_max_linear_mps(2.0);
  c.mutable_detour_planner()->set_horizon_s(0.5);
  c.mutable_detour_planner()->set_grid_resolution_m(0.05);
  const Surroundings::Config s = Surroundings::Config::From(c);
  EXPECT_DOUBLE_EQ(s.clearance_m, 0.5);
  EXPECT_DOUBLE_EQ(s.lookahead_m, 2.0) << "the slow-down ramp and a horizon at full speed";
  EXPECT_DOUBLE_EQ(s.grid_resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(s.goal_radius_m, c.safe_distance_m());
}

TEST(SurroundingsTest, TheSpeedCapRampsOverTheSlowDownDistance) {
  const std::vector<MountedScan> none;
  Surroundings::Config cfg = Defaults();  // 0.8 m
  const Surroundings s(none, std::nullopt, cfg);
  EXPECT_EQ(s.SpeedCap(0, 1.5), 0);
  EXPECT_EQ(s.SpeedCap(-1, 1.5), 0);
  EXPECT_DOUBLE_EQ(s.SpeedCap(0.4, 1.5), 0.75);
  EXPECT_EQ(s.SpeedCap(5, 1.5), 1.5);
  cfg.slow_down_distance_m = 0;
  EXPECT_EQ(Surroundings(none, std::nullopt, cfg).SpeedCap(0.01, 1.5), 1.5) << "no ramp";
}

TEST(SurroundingsTest, ASeenTargetsLegsAreLeftOutButNeverDrivenInto) {
  auto scan = FullCircleScan();
  AddCircle(&scan, 1.0, 0.0, 0.06);
  const std::vector<MountedScan> scans = {MountedScan{&scan, {}}};
  FollowTarget seen{1.0, 0.0, 0.0};
  Surroundings s(scans, seen, Defaults());
  EXPECT_TRUE(std::isinf(s.path().FreeLength(0, true)));
  EXPECT_NEAR(s.PathThroughTarget().FreeLength(0, true), 1.0 - 0.06 - 0.45, 0.02);
  // Unseen (predicted), its place counts like any other point.
  FollowTarget unseen = seen;
  unseen.seen = false;
  Surroundings u(scans, unseen, Defaults());
  EXPECT_NEAR(u.path().FreeLength(0, true), 1.0 - 0.06 - 0.45, 0.02);
}

TEST(SurroundingsTest, TheFieldGoesRoundObstaclesToTheTargetsPlace) {
  // A wall across at 1.5 m with a gap on the left, the target beyond it.
  auto scan = FullCircleScan();
  for (double y = -2; y < 0.5; y += 0.05) AddCircle(&scan, 1.5, y, 0.02);
  const std::vector<MountedScan> scans = {MountedScan{&scan, {}}};
  Surroundings s(scans, FollowTarget{3.5, 0.0, 0.0}, Defaults());
  const NavigationField& field = s.field();
  const double from_robot = field.DistanceM(0, 0);
  ASSERT_TRUE(std::isfinite(from_robot));
  // Round the wall's end, longer than straight to within L_s of the target.
  EXPECT_GT(from_robot, 3.5 - 1.0 + 0.3);
  EXPECT_LT(field.DistanceM(0, 1.2), from_robot) << "the side of the gap is nearer";
}

// The path and the field are built on first use and kept for the step: a
// scan that changes after they were built (it does not, within a step)
// changes neither.
TEST(SurroundingsTest, PathAndFieldAreBuiltOncePerStep) {
  auto scan = FullCircleScan();
  const std::vector<MountedScan> scans = {MountedScan{&scan, {}}};
  Surroundings s(scans, FollowTarget{3.0, 0.0, 0.0}, Defaults());
  const double free = s.path().FreeLength(0, true);
  const double to_go = s.field().DistanceM(0, 0);
  ASSERT_TRUE(std::isinf(free));
  AddCircle(&scan, 1.0, 0.0, 0.1);  // a post straight ahead, after the build
  EXPECT_TRUE(std::isinf(s.path().FreeLength(0, true)));
  EXPECT_EQ(s.field().DistanceM(0, 0), to_go);
  // Built afresh, the post is there.
  Surroundings next(scans, FollowTarget{3.0, 0.0, 0.0}, Defaults());
  EXPECT_LT(next.path().FreeLength(0, true), 1.0);
  EXPECT_GT(next.field().DistanceM(0, 0), to_go);
  EXPECT_LT(s.PathThroughTarget().FreeLength(0, true), 1.0) << "built on each call";
}

}  // namespace
}  // namespace legd::following
