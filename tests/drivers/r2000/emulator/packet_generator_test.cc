#include "drivers/r2000/emulator/packet_generator.h"

#include <cmath>

#include "drivers/r2000/emulator/scan_scene.h"
#include "drivers/r2000/scan_assembler.h"
#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

// Assembled under the settings the packets were made with.
std::optional<LaserScan> Assemble(const std::vector<ScanPacket>& packets) {
  const PacketHeader& h = packets.at(0).header;
  ScanAssembler a({static_cast<int>(h.scan_frequency_mhz / 1000), h.num_points_scan});
  std::optional<LaserScan> out;
  for (const auto& p : packets) {
    // Through the bytes, as on the wire.
    auto parsed = ParseScanPacket(absl::MakeConstSpan(
        reinterpret_cast<const uint8_t*>(EncodeScanPacket(p).data()), EncodeScanPacket(p).size()));
    EXPECT_TRUE(parsed.ok()) << parsed.status();
    if (auto s = a.Add(*parsed)) out = s;
  }
  return out;
}

class PacketGeneratorTest : public ::testing::TestWithParam<PacketType> {};

TEST_P(PacketGeneratorTest, ScanSurvivesEncodeParseAssemble) {
  StaticScene scene;
  std::vector<float> ranges, amps;
  scene.Render(0, 0, 5040, &ranges, &amps);
  ranges[100] = INFINITY;  // a beam with no echo
  ScanOutputSettings s;
  s.packet_type = GetParam();
  s.samples_per_scan = 5040;
  s.scan_frequency_hz = 40;
  const auto packets = MakeScanPackets(s, 7, uint64_t{5663} << 32, ranges, amps);
  // As the real capture: 332 points per packet for A and C.
  const size_t per = GetParam() == PacketType::kB ? 221 : 332;
  EXPECT_EQ(packets.size(), (5040 + per - 1) / per);
  EXPECT_EQ(packets[0].header.num_points_packet, per);
  EXPECT_EQ(packets[1].header.first_angle,
            -1800000 + static_cast<int>(std::lround(per * 3600000.0 / 5040)));
  EXPECT_EQ(packets[0].header.angular_increment, 714);
  EXPECT_LE(packets[0].header.packet_size, 1404u);
  const auto scan = Assemble(packets);
  ASSERT_TRUE(scan.has_value());
  ASSERT_EQ(scan->ranges_m.size(), 5040u);
  EXPECT_NEAR(scan->angle_min_rad, -M_PI, 1e-9);
  EXPECT_NEAR(scan->angle_increment_rad, 2 * M_PI / 5040, 1e-9);
  EXPECT_EQ(scan->ranges_m[100], INFINITY) << "no echo: nothing within range";
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (i != 100) {
      EXPECT_NEAR(scan->ranges_m[i], ranges[i], 0.0006) << i;
    }
  }
  // Timestamps: each packet's first point, 1/(40 x 5040) s apart.
  const double dt = (packets[1].header.timestamp_s() - packets[0].header.timestamp_s()) / per;
  EXPECT_NEAR(dt, 1.0 / (40 * 5040), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, PacketGeneratorTest,
                         ::testing::Values(PacketType::kA, PacketType::kB, PacketType::kC));

TEST(PacketGeneratorTest, StartAngleMaxPointsClockwiseAndTheOldHeader) {
  std::vector<float> ranges(360), amps(360, 500);
  for (int i = 0; i < 360; ++i) ranges[i] = 1.0f + i * 0.01f;  // beam i at -180 + i degrees
  ScanOutputSettings s;
  s.samples_per_scan = 360;
  s.header_size = 60;
  s.start_angle = 0;  // beam 180
  s.max_num_points_scan = 90;
  auto packets = MakeScanPackets(s, 1, 0, ranges, amps);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0].header.header_size, 60);
  EXPECT_EQ(packets[0].header.num_points_scan, 90);
  EXPECT_EQ(packets[0].header.first_angle, 0);
  EXPECT_EQ(packets[0].distance_mm[0], 2800u);   // beam 180
  EXPECT_EQ(packets[0].distance_mm[89], 3690u);  // beam 269
  s.clockwise = true;
  packets = MakeScanPackets(s, 1, 0, ranges, amps);
  EXPECT_EQ(packets[0].header.angular_increment, -10000);
  EXPECT_EQ(packets[0].distance_mm[1], 2790u);  // beam 179: counting down
  // The whole scan, as legd asks for it (the assembler takes no other).
  s.max_num_points_scan = 0;
  packets = MakeScanPackets(s, 1, 0, ranges, amps);
  const auto scan = Assemble(packets);
  ASSERT_TRUE(scan.has_value());
  EXPECT_NEAR(scan->angle_increment_rad, -M_PI / 180, 1e-12);
  EXPECT_NEAR(scan->angle_min_rad, 0, 1e-12);
}

}  // namespace
}  // namespace legd::r2000
