// The R2000 packet parser and encoder on the real captures in
// ../shared/data/r2000/.

#include "drivers/r2000/scan_packet.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "gtest/gtest.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

using testing::kCaptureSettings;
using testing::ReadCapture;

TEST(ScanPacketTest, DecodesEveryPacketOfTheLargeCapture) {
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  ASSERT_EQ(raw.size(), 20u);
  std::vector<ScanPacket> packets;
  for (const auto& r : raw) {
    auto p = ParseScanPacket(r);
    ASSERT_TRUE(p.ok()) << p.status();
    packets.push_back(*p);
  }
  double prev_t = -1;
  for (size_t k = 0; k < packets.size(); ++k) {
    const auto& h = packets[k].header;
    EXPECT_EQ(h.type, PacketType::kC);
    EXPECT_EQ(h.header_size, 76);
    EXPECT_EQ(h.num_points_scan, 5040);
    EXPECT_EQ(h.scan_frequency_mhz, 40000u);
    EXPECT_EQ(h.angular_increment, 714);
    const bool last = h.first_index + h.num_points_packet == 5040;
    EXPECT_EQ(h.num_points_packet, last ? 60 : 332) << k;
    EXPECT_EQ(h.packet_size, last ? 316u : 1404u) << k;
    // first_angle = round(-1800000 + first_index * 3600000 / 5040)
    EXPECT_EQ(h.first_angle, std::lround(-1800000.0 + h.first_index * 3600000.0 / 5040)) << k;
    if (prev_t >= 0 && h.packet_number != 1) {
      EXPECT_NEAR(h.timestamp_s() - prev_t, 332.0 / 201600.0, 2e-5) << k;  // 1.6466 ms
    }
    prev_t = h.timestamp_s();
    for (size_t i = 0; i < packets[k].distance_mm.size(); ++i) {
      const uint32_t d = packets[k].distance_mm[i];
      if (d == 0xFFFFF) {
        EXPECT_EQ(packets[k].amplitude[i], 6);
        // No echo: nothing within range, +inf (free space), not unknown.
        EXPECT_EQ(PointRangeM(packets[k], i), std::numeric_limits<float>::infinity());
      } else {
        // The reference notes 296-2182 mm; the capture's valid points span
        // 296-3178 mm (an independent decode agrees), all within the R2000's
        // 30 m, with amplitudes in the valid 32-4095 band.
        EXPECT_GE(d, 296u);
        EXPECT_LE(d, 30000u);
        EXPECT_GE(packets[k].amplitude[i], 32);
        EXPECT_NEAR(PointRangeM(packets[k], i), d * 0.001, 1e-6);
      }
    }
  }
  // Scan 0 packet 1 to scan 1 packet 1: one revolution at 40 Hz.
  std::vector<double> starts;
  for (const auto& p : packets) {
    if (p.header.packet_number == 1) starts.push_back(p.header.timestamp_s());
  }
  ASSERT_GE(starts.size(), 2u);
  EXPECT_NEAR(starts[1] - starts[0], 0.025006, 1e-5);
}

TEST(ScanPacketTest, ParseEncodeParseRoundTrips) {
  for (const char* name : {"dump_r2000_C_large.txt", "dump_r2000_C.txt"}) {
    for (const auto& r : ReadCapture(name)) {
      auto p = ParseScanPacket(r);
      ASSERT_TRUE(p.ok()) << p.status();
      const std::string enc = EncodeScanPacket(*p);
      EXPECT_EQ(std::vector<uint8_t>(enc.begin(), enc.end()), r) << name;
      auto again = ParseScanPacket(
          absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(enc.data()), enc.size()));
      ASSERT_TRUE(again.ok());
      EXPECT_EQ(again->distance_mm, p->distance_mm);
    }
  }
  // Types A and B and the 60-byte v1.00 header, synthesised.
  for (auto type : {PacketType::kA, PacketType::kB}) {
    for (uint16_t hs : {uint16_t{60}, uint16_t{76}}) {
      ScanPacket p;
      p.header.type = type;
      p.header.header_size = hs;
      p.header.num_points_scan = 10;
      p.header.first_index = 4;
      p.header.first_angle = -1234;
      p.header.angular_increment = -3600;  // clockwise
      p.distance_mm = {100, 0xFFFFFFFFu, 30000};
      if (type == PacketType::kB) p.amplitude = {500, 600, 10};
      p.header.packet_size = static_cast<uint32_t>(hs + 3 * BytesPerPoint(type));
      const std::string enc = EncodeScanPacket(p);
      auto back = ParseScanPacket(
          absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(enc.data()), enc.size()));
      ASSERT_TRUE(back.ok()) << back.status();
      EXPECT_EQ(back->header.header_size, hs);
      EXPECT_EQ(back->header.angular_increment, -3600);
      EXPECT_EQ(back->distance_mm, p.distance_mm);
      EXPECT_EQ(PointRangeM(*back, 1), std::numeric_limits<float>::infinity());  // no echo
      if (type == PacketType::kB) {
        EXPECT_TRUE(std::isnan(PointRangeM(*back, 2)));  // amplitude < 32
      } else {
        EXPECT_NEAR(PointRangeM(*back, 2), 30.0, 1e-5);
      }
    }
  }
}

TEST(ScanPacketTest, BadPacketsAreErrors) {
  auto r = ReadCapture("dump_r2000_C_large.txt")[0];
  EXPECT_FALSE(ParseScanPacket(absl::MakeConstSpan(r.data(), 10)).ok());
  EXPECT_FALSE(ParseScanPacket(absl::MakeConstSpan(r.data(), r.size() - 1)).ok());
  auto bad = r;
  bad[0] = 0;
  EXPECT_FALSE(ParseScanPacket(bad).ok());
  bad = r;
  bad[8] = 20;  // header_size 20
  bad[9] = 0;
  EXPECT_FALSE(ParseScanPacket(bad).ok());
  bad = r;
  bad[40] = 0xFF;  // more points than fit
  EXPECT_FALSE(ParseScanPacket(bad).ok());
}

// A packet may carry no points (the header alone, packet_size ==
// header_size): its payload starts one past the last byte. Found by the
// stream fuzzer, which aborted on the span index there.
TEST(ScanPacketTest, AHeaderOnlyPacketHasNoPoints) {
  auto r = ReadCapture("dump_r2000_C_large.txt")[0];
  r.resize(76);
  r[4] = 76;  // packet_size 76
  r[5] = r[6] = r[7] = 0;
  r[40] = r[41] = 0;  // num_points_packet 0
  auto p = ParseScanPacket(r);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_TRUE(p->distance_mm.empty());
  EXPECT_TRUE(p->amplitude.empty());
  EXPECT_EQ(p->header.num_points_scan, 5040);
  const std::string again = EncodeScanPacket(*p);
  EXPECT_EQ(again.size(), 76u);
  EXPECT_TRUE(std::equal(again.begin(), again.end(), r.begin(),
                         [](char a, uint8_t b) { return static_cast<uint8_t>(a) == b; }));
}

}  // namespace
}  // namespace legd::r2000
