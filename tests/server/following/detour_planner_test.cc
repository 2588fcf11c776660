// The detour planner: the bearing the model steers along, and the arc or
// turn in place round what blocks the model's arc, with its config.

#include "server/following/detour_planner.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "tests/server/following/step_scene.h"

namespace legd::following {
namespace {

using testing::FullCircleScan;
using testing::PostAt;
using Scene = testing::StepScene;

TEST(DetourPlannerTest, WithAClearWayTheBearingIsTheTargets) {
  Scene s(FullCircleScan(), FollowTarget{3.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(s.planner.Bearing(*s.target, s.around), std::atan2(1.0, 3.0));
}

TEST(DetourPlannerTest, WithAPostInTheWayTheBearingIsRoundIt) {
  Scene s(PostAt(1.0, 0.0), FollowTarget{4.0, 0.0, 0.0});
  const double bearing = s.planner.Bearing(*s.target, s.around);
  EXPECT_GT(std::abs(bearing), 0.3) << "aims past the post's side";
  EXPECT_LT(std::abs(bearing), M_PI / 2);
  // Off, or near enough the target that the carrot is past its place:
  // straight at it.
  v1::FollowingControllerConfig off;
  off.set_detour(false);
  Scene no_detour(PostAt(1.0, 0.0), FollowTarget{4.0, 0.0, 0.0}, off);
  EXPECT_EQ(no_detour.planner.Bearing(*no_detour.target, no_detour.around), 0);
  Scene near(PostAt(0.8, 0.0), FollowTarget{1.5, 0.0, 0.0});
  EXPECT_EQ(near.planner.Bearing(*near.target, near.around), 0) << "gap 0.5 m < carrot 0.6 m";
}

TEST(DetourPlannerTest, ChoosesAFreeArcRoundAPostAheadWithinItsCurvatureLimit) {
  Scene s(PostAt(1.0, 0.05), FollowTarget{4.0, 0.0, 0.0});
  // Driving straight at 1 m/s, the stop zone capping it at 0.2 m/s.
  const auto d = s.planner.Choose(s.around, *s.target, 0.0, 1.0, 0.2);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->turn_rad, 0);
  EXPECT_GT(d->speed_mps, 0.2 + 0.05) << "worth it only for a real gain";
  EXPECT_GT(std::abs(d->curvature_per_m), 0.8) << "the default search turns tighter than 0.8 /m";
  // A tighter configured limit holds.
  v1::FollowingControllerConfig c;
  c.mutable_detour_planner()->set_max_curvature_per_m(0.8);
  Scene limited(PostAt(1.0, 0.05), FollowTarget{4.0, 0.0, 0.0}, c);
  const auto l = limited.planner.Choose(limited.around, *limited.target, 0.0, 1.0, 0.2);
  ASSERT_TRUE(l.has_value());
  EXPECT_LE(std::abs(l->curvature_per_m), 0.8 + 1e-12);
}

TEST(DetourPlannerTest, NoDetourWithoutAGain) {
  Scene s(FullCircleScan(), FollowTarget{4.0, 0.0, 0.0});
  EXPECT_FALSE(s.planner.Choose(s.around, *s.target, 0.0, 0.5, 0.5).has_value());
  EXPECT_FALSE(s.planner.Choose(s.around, *s.target, 0.0, 0.5, 0.46).has_value())
      << "within min_gain_mps of the cap";
}

TEST(DetourPlannerTest, TurnsInPlaceWhenEveryArcForwardIsBlocked) {
  // A post front-right within the clearance, the target ahead a little left.
  Scene s(PostAt(0.25, -0.3), FollowTarget{2.0, 0.5, 0.0});
  const auto d = s.planner.Choose(s.around, *s.target, 0.0, 0.1, 0.0);
  ASSERT_TRUE(d.has_value());
  EXPECT_GT(d->turn_rad, 0) << "away from the post, towards the target";
  EXPECT_EQ(d->speed_mps, 0);
  // Only the configured headings are tried: four is every 90°, and left
  // is the way out.
  v1::FollowingControllerConfig c;
  c.mutable_detour_planner()->set_turn_headings(4);
  Scene coarse(PostAt(0.25, -0.3), FollowTarget{2.0, 0.5, 0.0}, c);
  const auto q = coarse.planner.Choose(coarse.around, *coarse.target, 0.0, 0.1, 0.0);
  ASSERT_TRUE(q.has_value());
  EXPECT_DOUBLE_EQ(q->turn_rad, M_PI / 2);
}

}  // namespace
}  // namespace legd::following
