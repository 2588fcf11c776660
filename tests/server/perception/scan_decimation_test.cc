#include "server/perception/scan_decimation.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::perception {
namespace {

LaserScan Scan(int n) {
  LaserScan s;
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / n;
  s.range_max_m = 30;
  for (int i = 0; i < n; ++i) {
    s.ranges_m.push_back(1.0f + i);
    s.intensities.push_back(static_cast<float>(i));
    s.beam_time_offset_s.push_back(i * 1e-5f);
  }
  return s;
}

TEST(ScanDecimationTest, StridesTowardsTheModelsResolution) {
  constexpr double kLegTracker = 0.0061359;                // 0.3516°
  EXPECT_EQ(DetectionStride(Scan(1024), kLegTracker), 1);  // 0.35°: as trained
  EXPECT_EQ(DetectionStride(Scan(1440), kLegTracker), 1);  // 0.25°: 1.4, nearest 1
  EXPECT_EQ(DetectionStride(Scan(3600), kLegTracker), 4);  // 0.1°: 3.5 -> 4
  EXPECT_EQ(DetectionStride(Scan(5040), kLegTracker), 5);  // 0.071°: 4.9 -> 5
  EXPECT_EQ(DetectionStride(Scan(5040), 0), 1);            // switched off
  auto cw = Scan(5040);
  cw.angle_increment_rad = -cw.angle_increment_rad;  // clockwise
  EXPECT_EQ(DetectionStride(cw, kLegTracker), 5);
}

TEST(ScanDecimationTest, KeepsEveryStrideThBeam) {
  const LaserScan s = Scan(10);
  const LaserScan d = DecimateScan(s, 4);
  ASSERT_EQ(d.ranges_m.size(), 3u);  // beams 0, 4, 8
  EXPECT_EQ(d.ranges_m[1], 5.0f);
  EXPECT_EQ(d.intensities[2], 8.0f);
  EXPECT_FLOAT_EQ(d.beam_time_offset_s[1], 4e-5f);
  EXPECT_DOUBLE_EQ(d.angle_min_rad, s.angle_min_rad);
  EXPECT_DOUBLE_EQ(d.angle_increment_rad, 4 * s.angle_increment_rad);
}

}  // namespace
}  // namespace legd::perception
