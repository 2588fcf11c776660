// The assembler's rules about what a scan is and when it was.

#include "drivers/r2000/scan_assembler.h"

#include <cmath>
#include <vector>

#include "drivers/r2000/emulator/packet_generator.h"
#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

std::vector<perception::LaserScan> Assemble(ScanAssembler* a, const std::vector<ScanPacket>& packets) {
  std::vector<perception::LaserScan> out;
  for (const ScanPacket& p : packets) {
    if (auto s = a->Add(p)) out.push_back(std::move(*s));
  }
  return out;
}

// first_angle wraps at ±180°: a clockwise scan from the default start
// (-180°) jumps to +180° after its first beam, and a scan from start angle
// 0 wraps half-way.
TEST(ScanAssemblerTest, AScanAcrossPlusMinus180DegreesHasItsIncrement) {
  const std::vector<float> ranges(5040, 2.0f), amplitudes(5040, 500.0f);
  struct Case {
    bool clockwise;
    int32_t start_angle;
    double angle_min_rad;
  };
  for (const Case& c : {Case{true, -1800000, -M_PI}, Case{false, 0, 0.0}, Case{true, 0, 0.0}}) {
    ScanOutputSettings so;
    so.samples_per_scan = 5040;
    so.scan_frequency_hz = 40;
    so.clockwise = c.clockwise;
    so.start_angle = c.start_angle;
    ScanAssembler a;
    const auto scans = Assemble(&a, MakeScanPackets(so, 0, 0, ranges, amplitudes));
    ASSERT_EQ(scans.size(), 1u);
    EXPECT_NEAR(scans[0].angle_increment_rad, (c.clockwise ? -2 : 2) * M_PI / 5040, 1e-9) << c.start_angle;
    EXPECT_NEAR(scans[0].angle_min_rad, c.angle_min_rad, 1e-6) << c.start_angle;
  }
}

}  // namespace
}  // namespace legd::r2000
