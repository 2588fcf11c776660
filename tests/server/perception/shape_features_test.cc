// The shape features describe the object, not the laser: the same leg seen
// with 0.1° beams at 1 m and 0.35° beams at 2.5 m gives about the same
// values, where the rich set's sums and counts differ several times over.

#include "server/perception/shape_features.h"

#include <cmath>

#include "gtest/gtest.h"
#include "server/perception/scan_segmenter.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::perception {
namespace {

constexpr double kDeg = M_PI / 180;

// A leg of radius 6 cm at `range` straight ahead, seen with `inc` beams.
ClusterFeatures LegSeenAt(double range, double inc) {
  const int n = static_cast<int>(std::round(0.6 / inc));
  LaserScan scan = testing::EmptyScan(n, -0.3, inc);
  testing::AddCircle(&scan, range, 0, 0.06);
  const auto clusters = SegmentScan(scan, testing::LegSegmentation(1));
  EXPECT_EQ(clusters.size(), 1u);
  return ComputeFeatures(clusters.at(0), scan);
}

TEST(ShapeFeaturesTest, ALegLooksTheSameToAFineCloseLaserAndACoarseFarOne) {
  const ClusterFeatures fine = LegSeenAt(1.0, 0.1 * kDeg);
  const ClusterFeatures coarse = LegSeenAt(2.5, 0.35 * kDeg);
  // The raw count differs about 6x; the averaged one by what whole runs
  // allow (1.5 cm between the coarse laser's points is kept as it is).
  EXPECT_GT(fine.num_points, 5 * coarse.num_points);
  EXPECT_NEAR(fine.shape_points, coarse.shape_points, 2);
  EXPECT_NEAR(fine.shape_radius_m, 0.06, 0.01);
  EXPECT_NEAR(coarse.shape_radius_m, 0.06, 0.01);
  EXPECT_NEAR(fine.shape_girth_m, coarse.shape_girth_m, 0.03);
  EXPECT_NEAR(fine.shape_std_m, coarse.shape_std_m, 0.01);
  EXPECT_NEAR(fine.shape_iav_rad, coarse.shape_iav_rad, 0.25);
  EXPECT_NEAR(fine.shape_bulge, coarse.shape_bulge, 0.1);
  EXPECT_NEAR(fine.shape_spacing_ratio, coarse.shape_spacing_ratio, 0.3);
  // A circle's points lie on it: small residuals, clearly not a line.
  EXPECT_LT(fine.shape_circularity_m, 0.003);
  EXPECT_GT(fine.shape_linearity_m, 0.01);
}

TEST(ShapeFeaturesTest, AFlatRunIsAStraightLine) {
  // A wall facing the laser, 0.3 m of it at 2 m, 0.25° beams.
  std::vector<std::pair<double, double>> xy;
  for (double y = -0.15; y <= 0.15; y += 2 * std::tan(0.25 * kDeg)) xy.push_back({2.0, y});
  const LaserScan scan = testing::EmptyScan(100, -0.2, 0.25 * kDeg);
  const ClusterFeatures f = ComputeFeatures(testing::ClusterOf(xy), scan);
  EXPECT_NEAR(f.shape_linearity_m, 0, 1e-9);
  EXPECT_NEAR(f.shape_bulge, 0, 1e-9);
  EXPECT_NEAR(f.shape_iav_rad, M_PI, 1e-6);
  EXPECT_EQ(f.shape_radius_m, 1.0);  // no circle, or a huge one: capped
  EXPECT_NEAR(f.shape_spacing_ratio, 1.0, 0.05);
}

TEST(ShapeFeaturesTest, AveragesRunsOfBeamsFinerThanTwoCentimetres) {
  // 1 m at 0.1°: 1.75 mm between beams, so runs of 11 become one point.
  std::vector<std::pair<double, double>> xy;
  for (int i = 0; i < 66; ++i) xy.push_back({1.0, (i - 33) * std::tan(0.1 * kDeg)});
  const LaserScan scan = testing::EmptyScan(100, -0.1, 0.1 * kDeg);
  const ClusterFeatures f = ComputeFeatures(testing::ClusterOf(xy), scan);
  EXPECT_EQ(f.shape_points, 6);
  // Coarser than 2 cm (5 m at 0.5°: 4.4 cm): every point kept.
  std::vector<std::pair<double, double>> far;
  for (int i = 0; i < 4; ++i) far.push_back({5.0, (i - 2) * 5.0 * std::tan(0.5 * kDeg)});
  const ClusterFeatures g =
      ComputeFeatures(testing::ClusterOf(far), testing::EmptyScan(100, -0.1, 0.5 * kDeg));
  EXPECT_EQ(g.shape_points, 4);
}

TEST(ShapeFeaturesTest, FallbacksForTinyAndDegenerateClusters) {
  const LaserScan scan = testing::EmptyScan(100, -1.0, 0.01);
  for (const auto& xy : std::vector<std::vector<std::pair<double, double>>>{
           {{1, 0}}, {{1, 0}, {1, 0.01}}, {{1, 0}, {1, 0}, {1, 0}}, {{0, 0}, {0, 0}, {0, 0}}}) {
    const ClusterFeatures f = ComputeFeatures(testing::ClusterOf(xy), scan);
    for (double v : FeatureVector(f, FeatureSet::kShape)) EXPECT_TRUE(std::isfinite(v));
    EXPECT_EQ(f.shape_radius_m, 1.0);
    EXPECT_EQ(f.shape_circularity_m, 0.0);
  }
  // 5 cm apart with 0.05 rad beams at 1 m: coarser than 2 cm, kept as two.
  const ClusterFeatures two =
      ComputeFeatures(testing::ClusterOf({{1, 0}, {1, 0.05}}), testing::EmptyScan(100, -1.0, 0.05));
  EXPECT_EQ(two.shape_points, 2);
  EXPECT_NEAR(two.shape_girth_m, 0.05, 1e-12);
  EXPECT_EQ(two.shape_iav_rad, M_PI);
  EXPECT_EQ(two.shape_bulge, 0.0);
  EXPECT_EQ(FeatureNames(FeatureSet::kShape).size(), FeatureVector(two, FeatureSet::kShape).size());
}

}  // namespace
}  // namespace legd::perception
