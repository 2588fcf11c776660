// Re-sampling a cluster as another laser sees it: the same object, the new
// laser's beam count at the new range, the original's neighbours.

#include "tools/train/cluster_resampler.h"

#include <cmath>

#include "gtest/gtest.h"
#include "server/perception/cluster_features.h"
#include "server/perception/scan_segmenter.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::train {
namespace {

constexpr double kDeg = M_PI / 180;

// A leg of radius 6 cm at 2 m, bearing 30°, seen with 0.35° beams.
LaserScan LegScan() {
  LaserScan scan = perception::testing::EmptyScan(1029, -M_PI, 0.35 * kDeg);
  perception::testing::AddCircle(&scan, 2 * std::cos(30 * kDeg), 2 * std::sin(30 * kDeg), 0.06);
  return scan;
}

perception::PointCluster Leg() {
  auto clusters = perception::SegmentScan(LegScan(), perception::testing::LegSegmentation());
  EXPECT_EQ(clusters.size(), 1u);
  return clusters.at(0);
}

TEST(ClusterResamplerTest, TheSameLaserAtTheSameRangeSeesTheSameObject) {
  const auto leg = Leg();
  std::mt19937_64 rng(1);
  Viewpoint view{2.0, 0.35 * kDeg, 0.0, 0.5};
  const auto r =
      ResampleCluster(leg, true, true, view, perception::testing::LegSegmentation(), &rng);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(static_cast<double>(r->cluster.points.size()), static_cast<double>(leg.points.size()),
              1);
  const auto a = perception::ComputeFeatures(leg, LegScan());
  const auto b = perception::ComputeFeatures(r->cluster, r->scan);
  EXPECT_NEAR(a.width_m, b.width_m, 0.015);
  EXPECT_NEAR(std::hypot(r->cluster.mean_x, r->cluster.mean_y), 2.0, 0.02);
}

TEST(ClusterResamplerTest, BeamsAndRangeSetHowManyPointsHit) {
  const auto leg = Leg();
  const size_t n = leg.points.size();
  std::mt19937_64 rng(1);
  // Twice as far: half the points; beams three times finer: three times more.
  const auto far = ResampleCluster(leg, true, true, {4.0, 0.35 * kDeg, 0.0, 0.3},
                                   perception::testing::LegSegmentation(), &rng);
  ASSERT_TRUE(far.has_value());
  EXPECT_NEAR(static_cast<double>(far->cluster.points.size()), n / 2.0, 1.5);
  const auto fine = ResampleCluster(leg, true, true, {2.0, 0.35 * kDeg / 3, 0.0, 0.3},
                                    perception::testing::LegSegmentation(), &rng);
  ASSERT_TRUE(fine.has_value());
  EXPECT_NEAR(static_cast<double>(fine->cluster.points.size()), 3.0 * n, 4);
  // So far that fewer than min_points hit: the segmentation drops it.
  EXPECT_FALSE(ResampleCluster(leg, true, true, {30.0, 0.5 * kDeg, 0.0, 0.3},
                               perception::testing::LegSegmentation(), &rng));
}

TEST(ClusterResamplerTest, TheNeighboursKeepTheOcclusionFeatures) {
  const auto leg = Leg();
  std::mt19937_64 rng(1);
  for (bool before : {false, true}) {
    for (bool after : {false, true}) {
      const auto r = ResampleCluster(leg, before, after, {3.0, 0.25 * kDeg, 0.0, 0.0},
                                     perception::testing::LegSegmentation(), &rng);
      ASSERT_TRUE(r.has_value());
      const auto f = perception::ComputeFeatures(r->cluster, r->scan);
      EXPECT_EQ(f.occluded_right, before ? 0 : 1);
      EXPECT_EQ(f.occluded_left, after ? 0 : 1);
    }
  }
}

TEST(ClusterResamplerTest, NoiseBlursTheRangesAndBadInputGivesNothing) {
  const auto leg = Leg();
  std::mt19937_64 a(7), b(7);
  const auto x = ResampleCluster(leg, true, true, {2.0, 0.2 * kDeg, 0.02, 0.1},
                                 perception::testing::LegSegmentation(), &a);
  const auto y = ResampleCluster(leg, true, true, {2.0, 0.2 * kDeg, 0.02, 0.1},
                                 perception::testing::LegSegmentation(), &b);
  const auto clean = ResampleCluster(leg, true, true, {2.0, 0.2 * kDeg, 0.0, 0.1},
                                     perception::testing::LegSegmentation(), &a);
  ASSERT_TRUE(x && y && clean);
  // Deterministic for a seed (beams with no return are NaN, never equal).
  const auto valid = [](const LaserScan& s) {
    std::vector<float> v;
    for (float r : s.ranges_m) v.push_back(std::isnan(r) ? -1.0f : r);
    return v;
  };
  EXPECT_EQ(valid(x->scan), valid(y->scan));
  EXPECT_NE(valid(x->scan), valid(clean->scan));
  perception::PointCluster one;
  one.points.push_back(leg.points.front());
  EXPECT_FALSE(ResampleCluster(one, true, true, {2.0, 0.2 * kDeg, 0.0, 0.0},
                               perception::testing::LegSegmentation(), &a));
  EXPECT_FALSE(ResampleCluster(leg, true, true, {2.0, 0.0, 0.0, 0.0},
                               perception::testing::LegSegmentation(), &a));
  EXPECT_FALSE(ResampleCluster(leg, true, true, {0.0, 0.2 * kDeg, 0.0, 0.0},
                               perception::testing::LegSegmentation(), &a));
  EXPECT_FALSE(ResampleCluster(leg, true, true, {2.0, 0.2 * kDeg, -0.01, 0.0},
                               perception::testing::LegSegmentation(), &a));
}

}  // namespace
}  // namespace legd::train
