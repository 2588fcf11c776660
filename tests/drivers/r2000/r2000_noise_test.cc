// The simulated R2000's range noise is the real one's: measured on the real
// capture, the same beams in two consecutive revolutions 25 ms apart.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "drivers/r2000/scan_packet.h"
#include "gtest/gtest.h"
#include "legd/v1/scenario.pb.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(R2000NoiseTest, TheSimulatedLidarHasTheRealR2000sRangeNoise) {
  // scan number → beam index → range (m), valid beams only.
  std::map<int, std::map<int, double>> scans;
  for (const auto& p : testing::ReadCapturePackets("dump_r2000_C_large.txt")) {
    for (size_t i = 0; i < p.distance_mm.size(); ++i) {
      const float r = PointRangeM(p, i);
      if (std::isfinite(r))
        scans[p.header.scan_number][p.header.first_index + static_cast<int>(i)] = r;
    }
  }
  ASSERT_EQ(scans.size(), 2u) << "one full revolution and the start of the next";
  const auto& first = scans.begin()->second;
  const auto& second = std::next(scans.begin())->second;
  std::vector<double> diffs;
  for (const auto& [beam, r] : second) {
    if (auto it = first.find(beam); it != first.end()) diffs.push_back(r - it->second);
  }
  ASSERT_GT(diffs.size(), 1000u);
  // Robust spread of the difference (the median absolute deviation, so an
  // edge or a mover in the 25 ms does not count); one scan's sigma is the
  // difference's over sqrt(2).
  const double centre = Median(diffs);
  std::vector<double> dev;
  for (double x : diffs) dev.push_back(std::abs(x - centre));
  const double sigma_m = 1.4826 * Median(dev) / std::sqrt(2.0);
  std::printf("real R2000 range noise: sigma %.1f mm over %zu beams\n", sigma_m * 1000,
              diffs.size());
  EXPECT_GT(sigma_m, 0.004);
  EXPECT_LT(sigma_m, 0.013);
  // The simulator's default and the built-in scenarios use it (to 1 mm).
  EXPECT_NEAR(v1::LidarSpec().range_noise_m(), sigma_m, 0.001);
}

}  // namespace
}  // namespace legd::r2000
