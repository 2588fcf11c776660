// The detour ranking's navigation function: path distance round obstacles.

#include "server/following/navigation_field.h"

#include <cmath>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace legd::following {
namespace {

using Points = std::vector<std::pair<double, double>>;

// A wall of points every 2 cm along x = `x` for y in [y0, y1].
void AddWallAlongY(double x, double y0, double y1, Points* pts) {
  for (double y = y0; y <= y1 + 1e-9; y += 0.02) pts->emplace_back(x, y);
}

NavigationField::Options Options() {
  NavigationField::Options o;
  o.resolution_m = 0.05;
  o.clearance_m = 0.45;
  o.goal_radius_m = 1.0;
  return o;
}

TEST(NavigationFieldTest, InTheOpenItIsTheStraightDistanceToTheGoalRegion) {
  const NavigationField f({}, 4.0, 0.0, Options());
  EXPECT_TRUE(f.reachable());
  EXPECT_NEAR(f.DistanceM(0, 0), 3.0, 0.06);
  EXPECT_EQ(f.DistanceM(3.5, 0), 0);  // inside the goal region
  // Off the axis the 8-connected grid overestimates by at most ~8 %.
  const double straight = std::hypot(4.0 - 1.0, 0 - 1.2) - 1.0;
  EXPECT_GE(f.DistanceM(1.0, 1.2), straight - 0.06);
  EXPECT_LE(f.DistanceM(1.0, 1.2), straight * 1.09 + 0.06);
  EXPECT_TRUE(std::isinf(f.DistanceM(50, 0))) << "outside the grid";
}

TEST(NavigationFieldTest, AWallIsGoneRoundThroughItsGap) {
  // A wall at x = 2 from y = -3 to 3 with a 1.4 m gap at y in [1, 2.4].
  Points wall;
  AddWallAlongY(2.0, -3.0, 1.0, &wall);
  AddWallAlongY(2.0, 2.4, 3.0, &wall);
  NavigationField::Options o = Options();
  o.border_m = 3.5;
  const NavigationField f(wall, 4.5, 0.0, o);
  ASSERT_TRUE(f.reachable());
  // From the robot: up to the gap's middle (2, 1.7), then to within 1 m of the goal.
  const double via_gap = std::hypot(2.0, 1.7) + std::hypot(2.5, 1.7) - 1.0;
  EXPECT_GT(f.DistanceM(0, 0), std::hypot(4.5, 0) - 1.0 + 0.5) << "longer than the straight way";
  EXPECT_NEAR(f.DistanceM(0, 0), via_gap, 0.35);
  // Heading for the gap is progress, heading straight at the wall is not.
  EXPECT_LT(f.DistanceM(0.3, 0.4), f.DistanceM(0, 0));
  EXPECT_GT(f.DistanceM(0.4, -0.3), f.DistanceM(0.3, 0.4));
  EXPECT_TRUE(std::isinf(f.DistanceM(2.0, 0.0))) << "on the wall";
  EXPECT_TRUE(std::isinf(f.DistanceM(1.7, 0.0))) << "within the clearance of the wall";
}

TEST(NavigationFieldTest, AGapNarrowerThanTheFootprintIsClosed) {
  for (const double gap : {0.6, 1.2}) {
    // A wall across everything but the gap (centred on y = 0).
    Points wall;
    AddWallAlongY(2.0, -10.0, -gap / 2, &wall);
    AddWallAlongY(2.0, gap / 2, 10.0, &wall);
    const NavigationField f(wall, 4.5, 0.0, Options());
    // Clearance 0.45: the footprint needs 0.9 m.
    EXPECT_EQ(std::isfinite(f.DistanceM(0, 0)), gap > 0.9) << "gap " << gap;
    EXPECT_EQ(f.reachable(), gap > 0.9) << "gap " << gap;
  }
}

TEST(NavigationFieldTest, APostRightAheadIsGoneRoundEitherSide) {
  // The robot stopped 0.5 m before a post, the target 4 m beyond: sideways
  // is progress, straight on is blocked.
  Points post;
  for (int i = 0; i < 24; ++i)
    post.emplace_back(0.5 + 0.025 * std::cos(i * M_PI / 12), 0.025 * std::sin(i * M_PI / 12));
  const NavigationField f(post, 4.5, 0.0, Options());
  EXPECT_TRUE(std::isinf(f.DistanceM(0.2, 0.0)));
  EXPECT_LT(f.DistanceM(0.05, 0.3), f.DistanceM(0, 0));
  EXPECT_LT(f.DistanceM(0.05, -0.3), f.DistanceM(0, 0));
  EXPECT_NEAR(f.DistanceM(0.05, 0.3), f.DistanceM(0.05, -0.3), 0.06) << "symmetric";
}

}  // namespace
}  // namespace legd::following
