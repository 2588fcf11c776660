#include "server/perception/cluster_features.h"

#include <cmath>

#include "gtest/gtest.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::perception {
namespace {

using testing::ClusterOf;
using testing::EmptyScan;

void ExpectAllFinite(const ClusterFeatures& f) {
  for (double v : FeatureVector(f, FeatureSet::kRich)) EXPECT_TRUE(std::isfinite(v));
  for (double v : FeatureVector(f, FeatureSet::kPaper)) EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isfinite(f.distance_m));
  EXPECT_TRUE(std::isfinite(f.distance_per_point_m));
}

TEST(ClusterFeaturesTest, RightAngleByHand) {
  // (1,0) (1,1) (2,1): two unit segments meeting at a right angle.
  const LaserScan scan = EmptyScan(100, -1.0, 0.01);
  const ClusterFeatures f = ComputeFeatures(ClusterOf({{1, 0}, {1, 1}, {2, 1}}), scan);
  EXPECT_DOUBLE_EQ(f.num_points, 3);
  EXPECT_DOUBLE_EQ(f.girth_m, 2.0);
  EXPECT_DOUBLE_EQ(f.boundary_length_m, 2.0);
  EXPECT_NEAR(f.width_m, std::sqrt(2.0), 1e-12);
  // mean (4/3, 2/3): squared distances 5/9 + 2/9 + 5/9 = 12/9; / (n-1) = 2/3.
  EXPECT_NEAR(f.std_m, std::sqrt(2.0 / 3.0), 1e-12);
  // Equal segments: regularity sqrt((2 - 4/3) / 2) with leg_tracker's /n.
  EXPECT_NEAR(f.boundary_regularity_m, std::sqrt((2.0 - 4.0 / 3.0) / 2.0), 1e-12);
  // Three points always lie on a circle: here the one with diameter (1,0)-(2,1).
  EXPECT_NEAR(f.radius_m, std::sqrt(2.0) / 2, 1e-9);
  EXPECT_NEAR(f.circularity_m2, 0.0, 1e-12);
  // Curvature of the triple: 4 * area / (1 * 1 * sqrt 2) with area 1/2, over n = 3.
  EXPECT_NEAR(f.mean_curvature, (4 * 0.5 / std::sqrt(2.0)) / 3, 1e-12);
  // Inscribed angle at the middle point: 90 degrees, over n = 3.
  EXPECT_NEAR(f.iav_rad, (M_PI / 2) / 3, 1e-12);
  // Median (1, 1): distance sqrt 2.
  EXPECT_NEAR(f.distance_m, std::sqrt(2.0), 1e-12);
  // Mean spacing 1 m; expected spacing at sqrt 2 m with 0.01 rad beams.
  EXPECT_NEAR(f.mean_spacing_m, 1.0, 1e-12);
  EXPECT_NEAR(f.spacing_ratio, 1.0 / (std::sqrt(2.0) * 0.01), 1e-9);
  ExpectAllFinite(f);
}

TEST(ClusterFeaturesTest, CollinearPointsHaveZeroLinearityAndNoCircle) {
  const LaserScan scan = EmptyScan(100, -1.0, 0.01);
  const ClusterFeatures f =
      ComputeFeatures(ClusterOf({{1, 0}, {1, 0.1}, {1, 0.2}, {1, 0.3}}), scan);
  EXPECT_NEAR(f.linearity_m2, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.radius_m, 0.0);
  EXPECT_DOUBLE_EQ(f.circularity_m2, 0.0);
  EXPECT_NEAR(f.girth_m, 0.3, 1e-12);
  EXPECT_NEAR(f.width_m, 0.3, 1e-12);
  EXPECT_NEAR(f.iav_rad, 2 * M_PI / 4, 1e-9);  // two straight angles over n = 4
  ExpectAllFinite(f);
}

TEST(ClusterFeaturesTest, OneTwoAndCoincidentPointsStayFinite) {
  const LaserScan scan = EmptyScan(100, -1.0, 0.01);
  const auto one = ComputeFeatures(ClusterOf({{2, 0}}), scan);
  EXPECT_DOUBLE_EQ(one.girth_m, 0);
  EXPECT_DOUBLE_EQ(one.width_m, 0);
  EXPECT_DOUBLE_EQ(one.std_m, 0);
  ExpectAllFinite(one);
  const auto two = ComputeFeatures(ClusterOf({{2, 0}, {2, 0.05}}), scan);
  EXPECT_NEAR(two.girth_m, 0.05, 1e-12);
  EXPECT_NEAR(two.width_m, 0.05, 1e-12);
  ExpectAllFinite(two);
  const auto same = ComputeFeatures(ClusterOf({{1, 1}, {1, 1}, {1, 1}, {1, 1}}), scan);
  EXPECT_DOUBLE_EQ(same.girth_m, 0);
  EXPECT_DOUBLE_EQ(same.mean_curvature, 0);
  ExpectAllFinite(same);
  const auto empty = ComputeFeatures(PointCluster{}, scan);
  ExpectAllFinite(empty);
}

TEST(ClusterFeaturesTest, OcclusionFlagsLookAtTheNeighbouringBeams) {
  LaserScan scan = EmptyScan(20, 0.0, 0.01);
  PointCluster c = ClusterOf({{2, 0.1}, {2, 0.12}, {2, 0.14}}, /*first_beam=*/5);
  for (auto& p : c.points) scan.ranges_m[p.beam] = p.range;
  // Both neighbours invalid: both flags stay 1.
  auto f = ComputeFeatures(c, scan);
  EXPECT_EQ(f.occluded_right, 1);
  EXPECT_EQ(f.occluded_left, 1);
  // A farther background on both sides: not occluded.
  scan.ranges_m[4] = 5;
  scan.ranges_m[8] = 5;
  f = ComputeFeatures(c, scan);
  EXPECT_EQ(f.occluded_right, 0);
  EXPECT_EQ(f.occluded_left, 0);
  // Something nearer on the left side hides it.
  scan.ranges_m[8] = 1;
  f = ComputeFeatures(c, scan);
  EXPECT_EQ(f.occluded_left, 1);
}

TEST(ClusterFeaturesTest, NamesMatchVectors) {
  ClusterFeatures f;
  EXPECT_EQ(FeatureNames(FeatureSet::kPaper).size(), FeatureVector(f, FeatureSet::kPaper).size());
  EXPECT_EQ(FeatureNames(FeatureSet::kRich).size(), FeatureVector(f, FeatureSet::kRich).size());
}

}  // namespace
}  // namespace legd::perception

namespace legd::perception {
namespace {

TEST(ClusterFeaturesTest, BasicFeaturesAgreeWithTheFullSet) {
  const LaserScan scan = testing::EmptyScan(100, -1.0, 0.01);
  const auto c = testing::ClusterOf({{1, 0}, {1.02, 0.05}, {1.05, 0.09}, {1.04, 0.12}});
  const auto full = ComputeFeatures(c, scan);
  const auto basic = ComputeBasicFeatures(c, scan);
  EXPECT_EQ(basic.girth_m, full.girth_m);
  EXPECT_EQ(basic.width_m, full.width_m);
  EXPECT_EQ(basic.num_points, full.num_points);
  EXPECT_EQ(basic.distance_m, full.distance_m);
  EXPECT_EQ(basic.spacing_ratio, full.spacing_ratio);
  EXPECT_EQ(basic.linearity_m2, 0);  // not computed
}

}  // namespace
}  // namespace legd::perception
