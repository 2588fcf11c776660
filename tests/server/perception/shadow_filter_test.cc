#include "server/perception/shadow_filter.h"

#include <cmath>

#include "gtest/gtest.h"
#include "server/perception/cluster_features.h"
#include "server/perception/scan_segmenter.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::perception {
namespace {

using testing::AddCircle;
using testing::EmptyScan;

constexpr double kInc = 0.0061359;  // leg_tracker's 0.35°

v1::ShadowFilterConfig On(double min_angle_deg = 10, uint32_t neighbors = 0) {
  v1::ShadowFilterConfig c;
  c.set_enabled(true);
  c.set_min_angle_deg(min_angle_deg);
  c.set_neighbors(neighbors);
  return c;
}

// Beams over ±30° with a wall x = wall_x_m facing the sensor.
LaserScan WallScan(double wall_x_m, double inc = kInc) {
  LaserScan s = EmptyScan(static_cast<int>(std::lround(1.0472 / std::abs(inc))),
                          inc > 0 ? -0.5236 : 0.5236, inc);
  for (size_t i = 0; i < s.ranges_m.size(); ++i)
    s.ranges_m[i] = static_cast<float>(wall_x_m / std::cos(s.BeamAngle(i)));
  return s;
}

int Valid(const LaserScan& s) {
  int n = 0;
  for (float r : s.ranges_m) n += s.IsValidRange(r);
  return n;
}

// The cluster of `s` whose mean is nearest (x, y).
PointCluster ClusterNear(const LaserScan& s, double x, double y) {
  v1::SegmentationConfig seg;
  seg.set_method(v1::SEGMENTATION_METHOD_EUCLIDEAN);
  seg.set_cluster_distance_m(0.13);
  seg.set_min_points(3);
  seg.set_max_points(1000);
  seg.set_max_detection_distance_m(10);
  PointCluster best;
  double best_d = 1e9;
  for (auto& c : SegmentScan(s, seg)) {
    const double d = std::hypot(c.mean_x - x, c.mean_y - y);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

TEST(ShadowFilterTest, AWallFacingTheSensorKeepsEveryPoint) {
  LaserScan s = WallScan(3.0);
  const int before = Valid(s);
  EXPECT_EQ(RemoveShadowPoints(On(), &s), 0);
  EXPECT_EQ(Valid(s), before);
}

TEST(ShadowFilterTest, TheBackgroundBesideALegGoesAndTheLegStays) {
  LaserScan s = WallScan(3.0);
  AddCircle(&s, 1.0, 0.0, 0.06);
  const PointCluster leg_before = ClusterNear(s, 1.0, 0.0);
  const ClusterFeatures raw = ComputeFeatures(leg_before, s);
  // Beside the leg the wall is valid and farther: not occluded either side.
  EXPECT_EQ(raw.occluded_right, 0);
  EXPECT_EQ(raw.occluded_left, 0);

  EXPECT_EQ(RemoveShadowPoints(On(), &s), 2);  // one wall beam each side
  EXPECT_FALSE(s.IsValidRange(s.ranges_m[leg_before.first_beam() - 1]));
  EXPECT_FALSE(s.IsValidRange(s.ranges_m[leg_before.last_beam() + 1]));
  const PointCluster leg = ClusterNear(s, 1.0, 0.0);
  EXPECT_EQ(leg.points.size(), leg_before.points.size()) << "the leg's own points are kept";
  // Now as in leg_tracker's training scans: no return beside the leg.
  const ClusterFeatures f = ComputeFeatures(leg, s);
  EXPECT_EQ(f.occluded_right, 1);
  EXPECT_EQ(f.occluded_left, 1);
}

TEST(ShadowFilterTest, NeighborsWidenTheGapAwayFromTheEdge) {
  LaserScan s = WallScan(3.0);
  AddCircle(&s, 1.0, 0.0, 0.06);
  const PointCluster leg = ClusterNear(s, 1.0, 0.0);
  EXPECT_EQ(RemoveShadowPoints(On(10, 3), &s), 8);
  for (int k = 1; k <= 4; ++k) {
    EXPECT_FALSE(s.IsValidRange(s.ranges_m[leg.first_beam() - k]));
    EXPECT_FALSE(s.IsValidRange(s.ranges_m[leg.last_beam() + k]));
  }
  EXPECT_TRUE(s.IsValidRange(s.ranges_m[leg.first_beam() - 5]));
  EXPECT_TRUE(s.IsValidRange(s.ranges_m[leg.first_beam()]));
}

TEST(ShadowFilterTest, AChainOfMixedPixelsGoesWithTheBackground) {
  LaserScan s = WallScan(3.0);
  AddCircle(&s, 1.0, 0.0, 0.06);
  const PointCluster leg = ClusterNear(s, 1.0, 0.0);
  const int edge = leg.last_beam();
  s.ranges_m[edge + 1] = 1.6f;  // straddling leg and wall
  s.ranges_m[edge + 2] = 2.3f;
  RemoveShadowPoints(On(), &s);
  for (int k = 1; k <= 3; ++k) EXPECT_FALSE(s.IsValidRange(s.ranges_m[edge + k])) << k;
  EXPECT_TRUE(s.IsValidRange(s.ranges_m[edge + 4]));
}

TEST(ShadowFilterTest, AGrazingWallGoesBelowTheAngleAndStaysAboveIt) {
  // A wall along the x axis at y = 0.3, seen from x < 0: beams near 0° meet
  // it at a grazing angle.
  for (const auto& [min_angle, expect_removed] : {std::pair{10.0, true}, std::pair{1.0, false}}) {
    LaserScan s = EmptyScan(200, 0.05, kInc);
    for (size_t i = 0; i < s.ranges_m.size(); ++i)
      s.ranges_m[i] = static_cast<float>(0.3 / std::sin(s.BeamAngle(i)));
    // At beam 0 (2.9°) the wall makes ~2.9° with the beam.
    const int removed = RemoveShadowPoints(On(min_angle), &s);
    EXPECT_EQ(removed > 0, expect_removed) << min_angle << "°: " << removed;
  }
}

TEST(ShadowFilterTest, ClockwiseScansAreFilteredTheSame) {
  LaserScan ccw = WallScan(3.0), cw = WallScan(3.0, -kInc);
  AddCircle(&ccw, 1.0, 0.2, 0.06);
  AddCircle(&cw, 1.0, 0.2, 0.06);
  EXPECT_EQ(RemoveShadowPoints(On(), &ccw), RemoveShadowPoints(On(), &cw));
  EXPECT_EQ(Valid(ccw), Valid(cw));
}

TEST(ShadowFilterTest, OffChangesNothing) {
  LaserScan s = WallScan(3.0);
  AddCircle(&s, 1.0, 0.0, 0.06);
  const auto before = s.ranges_m;
  v1::ShadowFilterConfig off;
  EXPECT_EQ(RemoveShadowPoints(off, &s), 0);
  for (size_t i = 0; i < before.size(); ++i)
    EXPECT_EQ(std::isnan(s.ranges_m[i]), std::isnan(before[i]));
}

}  // namespace
}  // namespace legd::perception
