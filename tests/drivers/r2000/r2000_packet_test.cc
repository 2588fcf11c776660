// The R2000 packet layer on the real captures in ../shared/data/r2000/.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>

#include "drivers/r2000/scan_assembler.h"
#include "drivers/r2000/scan_packet.h"
#include "drivers/r2000/stream_framer.h"
#include "gtest/gtest.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

using testing::kCaptureSettings;
using testing::ReadCapture;

TEST(R2000PacketTest, DecodesEveryPacketOfTheLargeCapture) {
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

TEST(R2000PacketTest, ParseEncodeParseRoundTrips) {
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

TEST(R2000PacketTest, BadPacketsAreErrors) {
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
TEST(R2000PacketTest, AHeaderOnlyPacketHasNoPoints) {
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

std::vector<uint8_t> Stream(const std::vector<std::vector<uint8_t>>& packets, std::mt19937* rng,
                            bool garbage) {
  std::vector<uint8_t> s;
  std::uniform_int_distribution<int> byte(0, 255), len(0, 40);
  for (const auto& p : packets) {
    if (garbage) {
      for (int i = len(*rng); i > 0; --i) s.push_back(static_cast<uint8_t>(byte(*rng)));
      // A false start: the magic, then junk.
      s.insert(s.end(), {0x5C, 0xA2, 0x43, 0x00, 0x01});
    }
    s.insert(s.end(), p.begin(), p.end());
  }
  return s;
}

TEST(R2000FramerTest, ResynchronisesAfterGarbageAndTornWrites) {
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  std::mt19937 rng(5);
  for (bool garbage : {false, true}) {
    const auto s = Stream(raw, &rng, garbage);
    StreamFramer f;
    std::vector<std::vector<uint8_t>> out;
    std::uniform_int_distribution<size_t> chunk(1, 3000);
    for (size_t pos = 0; pos < s.size();) {
      const size_t n = std::min(chunk(rng), s.size() - pos);
      f.Append(absl::MakeConstSpan(s.data() + pos, n));
      pos += n;
      std::vector<uint8_t> p;
      while (f.Next(&p)) out.push_back(p);
    }
    ASSERT_EQ(out.size(), raw.size()) << "garbage " << garbage;
    for (size_t i = 0; i < raw.size(); ++i) EXPECT_EQ(out[i], raw[i]);
    if (garbage) {
      EXPECT_GT(f.resyncs(), 0u);
    } else {
      EXPECT_EQ(f.resyncs(), 0u);
    }
  }
}

TEST(R2000AssemblerTest, BuildsTheFullScanFromSixteenPackets) {
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  ScanAssembler a(kCaptureSettings);
  std::vector<LaserScan> scans;
  for (const auto& r : raw) {
    if (auto s = a.Add(*ParseScanPacket(r))) scans.push_back(*s);
  }
  // 20 packets: a scan whose start is before the capture, then whole ones.
  ASSERT_GE(scans.size(), 1u);
  const auto& s = scans[0];
  EXPECT_EQ(s.ranges_m.size(), 5040u);
  EXPECT_NEAR(s.angle_min_rad, -M_PI, 1e-6);
  EXPECT_NEAR(s.angle_increment_rad, 2 * M_PI / 5040, 1e-9);
  int valid = 0;
  for (float r : s.ranges_m) valid += std::isfinite(r);
  EXPECT_GT(valid, 4000);
  EXPECT_EQ(a.complete_scans(), scans.size());
}

TEST(R2000AssemblerTest, LossDropsTheScanOrPublishesItWithNaN) {
  auto raw = ReadCapture("dump_r2000_C_large.txt");
  std::vector<ScanPacket> packets;
  for (const auto& r : raw) packets.push_back(*ParseScanPacket(r));
  // Find one whole scan (packet 1 .. last) and drop its third packet.
  size_t start = 0;
  while (packets[start].header.packet_number != 1) ++start;
  std::vector<ScanPacket> lossy(packets.begin() + start, packets.begin() + start + 16);
  ASSERT_EQ(lossy.back().header.first_index + lossy.back().header.num_points_packet, 5040);
  lossy.erase(lossy.begin() + 2);
  // Packets may arrive out of order across one scan boundary, so it takes
  // the scan after next to show that this one will not complete.
  ScanPacket next = lossy.front();
  ++next.header.scan_number;
  lossy.push_back(next);
  ++next.header.scan_number;
  lossy.push_back(next);
  for (bool publish : {false, true}) {
    ScanAssembler a(kCaptureSettings, publish);
    std::optional<LaserScan> got;
    for (const auto& p : lossy) {
      if (auto s = a.Add(p)) got = s;
    }
    EXPECT_EQ(got.has_value(), publish);
    EXPECT_EQ(a.incomplete_scans(), 1u);
    EXPECT_GE(a.lost_packets(), 1u);
    if (got) {
      int nan = 0;
      for (float r : got->ranges_m) nan += std::isnan(r);
      EXPECT_GE(nan, 332);
    }
  }
}

TEST(R2000AssemblerTest, PacketsOfOneScanInAnyOrder) {
  auto raw = ReadCapture("dump_r2000_C_large.txt");
  std::vector<ScanPacket> packets;
  for (const auto& r : raw) packets.push_back(*ParseScanPacket(r));
  size_t start = 0;
  while (packets[start].header.packet_number != 1) ++start;
  std::vector<ScanPacket> scan(packets.begin() + start, packets.begin() + start + 16);
  ScanAssembler in_order(kCaptureSettings);
  std::optional<LaserScan> expected;
  for (const auto& p : scan) {
    if (auto s = in_order.Add(p)) expected = s;
  }
  ASSERT_TRUE(expected.has_value());
  std::mt19937 rng(5);
  std::shuffle(scan.begin(), scan.end(), rng);
  ScanAssembler a(kCaptureSettings);
  std::optional<LaserScan> got;
  for (const auto& p : scan) {
    if (auto s = a.Add(p)) got = s;
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(a.lost_packets(), 0u);
  EXPECT_NEAR(got->angle_min_rad, expected->angle_min_rad, 1e-12);
  EXPECT_NEAR(got->angle_increment_rad, expected->angle_increment_rad, 1e-15);
  for (size_t i = 0; i < got->ranges_m.size(); ++i) {
    if (std::isnan(expected->ranges_m[i])) {
      EXPECT_TRUE(std::isnan(got->ranges_m[i]));
    } else {
      EXPECT_EQ(got->ranges_m[i], expected->ranges_m[i]) << i;
    }
  }
}

TEST(R2000AssemblerTest, APacketLateAcrossTheScanBoundaryStillCompletesItsScan) {
  auto raw = ReadCapture("dump_r2000_C_large.txt");
  std::vector<ScanPacket> packets;
  for (const auto& r : raw) packets.push_back(*ParseScanPacket(r));
  size_t start = 0;
  while (packets[start].header.packet_number != 1) ++start;
  std::vector<ScanPacket> a(packets.begin() + start, packets.begin() + start + 16);
  std::vector<ScanPacket> b = a;
  for (auto& p : b) ++p.header.scan_number;
  std::vector<ScanPacket> order(a.begin(), a.end() - 1);
  order.push_back(b[0]);
  order.push_back(a.back());  // late
  order.insert(order.end(), b.begin() + 1, b.end());
  ScanAssembler asm_(kCaptureSettings);
  int scans = 0;
  for (const auto& p : order) scans += asm_.Add(p).has_value();
  EXPECT_EQ(scans, 2);
  EXPECT_EQ(asm_.incomplete_scans(), 0u);
  EXPECT_EQ(asm_.lost_packets(), 0u);
  // A packet of a scan already given up is late and dropped.
  std::vector<ScanPacket> c = a;
  for (auto& p : c) p.header.scan_number = static_cast<uint16_t>(p.header.scan_number + 2);
  for (const auto& p : c) asm_.Add(p);
  EXPECT_FALSE(asm_.Add(a[3]).has_value());
  EXPECT_EQ(asm_.rejected_packets(), 1u);
}

TEST(R2000AssemblerTest, SkippedScansCountAsLostAndOversizedPacketsAreRejected) {
  ScanAssembler a({10, 4});
  ScanPacket p;
  p.header.type = PacketType::kA;
  p.header.scan_frequency_mhz = 10000;
  p.header.num_points_scan = 4;
  p.header.packet_number = 1;
  p.header.angular_increment = 900000;
  p.distance_mm = {1000, 1000, 1000, 1000};
  p.header.scan_number = 10;
  EXPECT_TRUE(a.Add(p).has_value());
  p.header.scan_number = 13;  // 11 and 12 never came
  EXPECT_TRUE(a.Add(p).has_value());
  EXPECT_EQ(a.lost_packets(), 2u);
  p.header.scan_number = 0;  // the sensor rebooted: numbering restarts
  EXPECT_TRUE(a.Add(p).has_value());
  EXPECT_EQ(a.rejected_packets(), 0u);
  p.header.first_index = 2;  // 2 + 4 points > 4
  EXPECT_FALSE(a.Add(p).has_value());
  EXPECT_EQ(a.rejected_packets(), 1u);
}

// Found by r2000_stream_fuzzer: first_angle extremes overflowed the
// increment estimate, and |INT32_MIN| overflowed the full-circle check
// (which CheckPacket now makes before the assembler: PacketCheckTest).
TEST(R2000AssemblerTest, ExtremeAnglesDoNotOverflow) {
  ScanAssembler a({10, 2});
  ScanPacket p;
  p.header.type = PacketType::kA;
  p.header.scan_frequency_mhz = 10000;
  p.header.num_points_scan = 2;
  p.header.packet_number = 1;
  p.header.first_angle = std::numeric_limits<int32_t>::min();
  p.header.angular_increment = 1800000;
  p.distance_mm = {1000};
  EXPECT_FALSE(a.Add(p).has_value());
  p.header.packet_number = 2;
  p.header.first_index = 1;
  p.header.first_angle = std::numeric_limits<int32_t>::max();
  const auto s = a.Add(p);
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE(std::isfinite(s->angle_increment_rad));
  EXPECT_TRUE(std::isfinite(s->angle_min_rad));
  ScanAssembler b({10, 1});
  p.header.num_points_scan = 1;
  p.header.first_index = 0;
  p.header.angular_increment = -3600000;
  EXPECT_TRUE(b.Add(p).has_value());
}

TEST(R2000AssemblerTest, ScanNumberWrapAndClockwiseRotation) {
  ScanAssembler a({10, 8});
  for (uint16_t scan : {uint16_t{65535}, uint16_t{0}}) {
    for (uint16_t k = 0; k < 2; ++k) {
      ScanPacket p;
      p.header.type = PacketType::kA;
      p.header.scan_number = scan;
      p.header.packet_number = static_cast<uint16_t>(k + 1);
      p.header.scan_frequency_mhz = 10000;
      p.header.num_points_scan = 8;
      p.header.first_index = static_cast<uint16_t>(4 * k);
      p.header.angular_increment = -450000;  // clockwise, 45 degrees
      p.header.first_angle = 1800000 - 4 * k * 450000;
      p.distance_mm = {1000, 2000, 3000, 4000};
      auto s = a.Add(p);
      if (k == 1) {
        ASSERT_TRUE(s.has_value()) << scan;
        EXPECT_EQ(s->sequence, scan);
        EXPECT_NEAR(s->angle_increment_rad, -M_PI / 4, 1e-12);
        EXPECT_NEAR(s->angle_min_rad, M_PI, 1e-12);
      }
    }
  }
  EXPECT_EQ(a.complete_scans(), 2u);
}

}  // namespace
}  // namespace legd::r2000
