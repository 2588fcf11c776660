#include "server/perception/scan_segmenter.h"

#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::perception {
namespace {

using testing::AddCircle;
using testing::EmptyScan;

v1::SegmentationConfig Defaults() {
  v1::SegmentationConfig c;
  MaterializeDefaults(&c);
  return c;
}

TEST(ScanSegmenterTest, EmptyAndAllInvalidScansGiveNoClusters) {
  LaserScan empty;
  EXPECT_TRUE(SegmentScan(empty, Defaults()).empty());
  LaserScan invalid = EmptyScan(360, -M_PI, 2 * M_PI / 360);
  invalid.ranges_m[0] = INFINITY;
  invalid.ranges_m[1] = -INFINITY;
  invalid.ranges_m[2] = 0.01f;  // below range_min
  invalid.ranges_m[3] = 30.0f;  // == range_max
  invalid.ranges_m[4] = 99.0f;
  EXPECT_TRUE(SegmentScan(invalid, Defaults()).empty());
  EXPECT_TRUE(ValidPoints(invalid).empty());
}

TEST(ScanSegmenterTest, TwoLegsApartAreTwoClustersWithTheirMeans) {
  LaserScan s = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&s, 2.0, 0.15, 0.06);
  AddCircle(&s, 2.0, -0.15, 0.06);
  const auto clusters = SegmentScan(s, Defaults());
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].mean_y, -0.15, 0.05);  // ordered by first beam (angle)
  EXPECT_NEAR(clusters[1].mean_y, 0.15, 0.05);
  for (const auto& c : clusters) {
    EXPECT_GE(c.points.size(), 3u);
    EXPECT_NEAR(c.mean_x, 2.0 - 0.06 * 0.7, 0.05);
  }
}

TEST(ScanSegmenterTest, EuclideanJoinsAcrossAnInvalidBeamJumpDistanceToo) {
  LaserScan s = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&s, 1.0, 0.0, 0.08);
  s.ranges_m[720] = NAN;  // a dropped return in the middle of the leg
  auto c = SegmentScan(s, Defaults());
  EXPECT_EQ(c.size(), 1u);
  auto cfg = Defaults();
  cfg.set_method(v1::SEGMENTATION_METHOD_JUMP_DISTANCE);
  EXPECT_EQ(SegmentScan(s, cfg).size(), 1u);
}

TEST(ScanSegmenterTest, EuclideanReachesBackToEarlierBeamsJumpDistanceDoesNot) {
  // Beam order a(near) b(far, between) c(near, close to a): region growing
  // joins a and c, jump distance splits at b.
  std::vector<ScanPoint> pts = {{0, 1.0f, 1.0, 0.0}, {1, 3.0f, 3.0, 0.01}, {2, 1.0f, 1.0, 0.05}};
  const auto eu = EuclideanClusters(pts, 0.01, 0.13);
  ASSERT_EQ(eu.size(), 2u);
  EXPECT_EQ(eu[0].points.size(), 2u);
  const auto jd = JumpDistanceClusters(pts, 0.13);
  EXPECT_EQ(jd.size(), 3u);
}

TEST(ScanSegmenterTest, FiltersByPointCountAndDistance) {
  LaserScan s = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&s, 0.0, 12.0, 0.2);  // beyond the 10 m default
  AddCircle(&s, 2.0, 0.0, 0.06);
  s.ranges_m[100] = 4.0f;  // a lone point
  auto c = SegmentScan(s, Defaults());
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].mean_x, 2.0, 0.1);
  EXPECT_NEAR(c[0].mean_y, 0.0, 0.1);
  auto cfg = Defaults();
  cfg.set_min_points(1);
  cfg.set_max_detection_distance_m(20);
  EXPECT_EQ(SegmentScan(s, cfg).size(), 3u);
}

TEST(ScanSegmenterTest, ClockwiseScansSegmentTheSame) {
  LaserScan ccw = EmptyScan(1440, -M_PI, 2 * M_PI / 1440);
  AddCircle(&ccw, 2.0, 0.3, 0.06);
  AddCircle(&ccw, 1.5, -0.4, 0.06);
  LaserScan cw = EmptyScan(1440, M_PI, -2 * M_PI / 1440);
  AddCircle(&cw, 2.0, 0.3, 0.06);
  AddCircle(&cw, 1.5, -0.4, 0.06);
  EXPECT_EQ(SegmentScan(ccw, Defaults()).size(), 2u);
  EXPECT_EQ(SegmentScan(cw, Defaults()).size(), 2u);
}

TEST(ScanSegmenterTest, NearTheSensorTheWindowCoversEverything) {
  // Points closer than the threshold: asin would be undefined; must not crash.
  std::vector<ScanPoint> pts = {{0, 0.1f, 0.1, 0.0}, {500, 0.08f, 0.02, 0.08}};
  EXPECT_EQ(EuclideanClusters(pts, 0.001, 0.13).size(), 1u);
}

}  // namespace
}  // namespace legd::perception
