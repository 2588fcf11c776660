// The assembler's rules about what a scan is and when it was, on the real
// capture: a scan's time is its first beam's whatever order its packets
// came in, a scan joined part-way is never published, and packets scanned
// with other settings or scans the device flags unusable are dropped and
// counted.

#include "drivers/r2000/scan_assembler.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "drivers/r2000/emulator/packet_generator.h"
#include "drivers/r2000/scan_status.h"
#include "gtest/gtest.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

using testing::kCaptureSettings;
using testing::ReadCapture;

constexpr int kCaptureFrequencyHz = kCaptureSettings.scan_frequency_hz;
constexpr int kCaptureSamples = kCaptureSettings.samples_per_scan;

// The capture's one whole scan (scan 0, packets 1..16).
std::vector<ScanPacket> WholeScan() {
  auto packets = testing::ReadCapturePackets("dump_r2000_C_large.txt");
  packets.resize(16);
  EXPECT_EQ(packets.front().header.first_index, 0);
  EXPECT_EQ(packets.back().header.first_index + packets.back().header.num_points_packet, 5040);
  return packets;
}

// `scan` renumbered by `plus`, its sensor times moved on by as many periods.
std::vector<ScanPacket> Later(std::vector<ScanPacket> scan, int plus) {
  for (ScanPacket& p : scan) {
    p.header.scan_number = static_cast<uint16_t>(p.header.scan_number + plus);
    p.header.timestamp_raw += static_cast<uint64_t>(plus * 4294967296.0 / kCaptureFrequencyHz);
  }
  return scan;
}

// `stream`, then `scan` renumbered as each of scans first..last.
std::vector<ScanPacket> FollowedBy(std::vector<ScanPacket> stream,
                                   const std::vector<ScanPacket>& scan, int first, int last) {
  for (int k = first; k <= last; ++k) {
    const auto next = Later(scan, k);
    stream.insert(stream.end(), next.begin(), next.end());
  }
  return stream;
}

std::string FlagsName(const ::testing::TestParamInfo<uint32_t>& info) {
  std::string name = DescribeStatus(info.param);
  std::replace(name.begin(), name.end(), ',', '_');
  return name;
}

std::vector<LaserScan> Assemble(ScanAssembler* a, const std::vector<ScanPacket>& packets) {
  std::vector<LaserScan> out;
  for (const ScanPacket& p : packets) {
    if (auto s = a->Add(p)) out.push_back(std::move(*s));
  }
  return out;
}

// Packet 1 of a made-up type-A scan at 10 Hz with `points_scan` points,
// one every `angular_increment` (1/10 000 degree).
ScanPacket MadeUpPacket(uint16_t points_scan, int32_t angular_increment) {
  ScanPacket p;
  p.header.type = PacketType::kA;
  p.header.scan_frequency_mhz = 10000;
  p.header.num_points_scan = points_scan;
  p.header.packet_number = 1;
  p.header.angular_increment = angular_increment;
  return p;
}

absl::Time SensorTime(const ScanPacket& p) {
  return absl::UnixEpoch() + absl::Seconds(p.header.timestamp_s());
}

TEST(ScanAssemblerTest, AScanIsStampedWithItsFirstBeamWhateverOrderItsPacketsCameIn) {
  const auto scan = WholeScan();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<ScanPacket> order = Later(scan, 1);
    std::shuffle(order.begin(), order.end(), rng);
    // Never the first beam's packet first, so the first packet seen is not it.
    if (order.front().header.first_index == 0) std::swap(order.front(), order.back());
    std::vector<ScanPacket> all = scan;
    all.insert(all.end(), order.begin(), order.end());
    ScanAssembler a(kCaptureSettings);
    const auto scans = Assemble(&a, all);
    ASSERT_EQ(scans.size(), 2u);
    EXPECT_EQ(scans[0].acquisition_time, SensorTime(scan[0]));
    EXPECT_EQ(scans[1].sequence, 1u);
    EXPECT_EQ(scans[1].acquisition_time, SensorTime(Later(scan, 1)[0])) << "trial " << trial;
  }
}

TEST(ScanAssemblerTest, APartialScanIsStampedBackFromItsLowestPacketByTheNegotiatedInterval) {
  const auto scan = WholeScan();
  std::vector<ScanPacket> lossy = Later(scan, 1);
  const absl::Time first_beam = SensorTime(lossy[0]);
  lossy.erase(lossy.begin());  // packet 1, beams 0..331, lost
  std::vector<ScanPacket> all = scan;
  all.insert(all.end(), lossy.begin(), lossy.end());
  ScanAssembler a(kCaptureSettings, /*publish_incomplete=*/true);
  const auto scans = Assemble(&a, FollowedBy(all, scan, 2, 3));
  const auto partial =
      std::find_if(scans.begin(), scans.end(), [](const auto& s) { return s.sequence == 1; });
  ASSERT_NE(partial, scans.end());
  EXPECT_TRUE(std::isnan(partial->ranges_m[0]));
  // Packet 2's time less 332 beams of 1/(40 x 5040) s: packet 1's time to
  // within the capture's packet-to-packet jitter (µs).
  EXPECT_NEAR(absl::ToDoubleSeconds(partial->acquisition_time - first_beam), 0, 5e-6);
}

TEST(ScanAssemblerTest, BeamOffsetsAreTheNegotiatedInterval) {
  ScanAssembler a(kCaptureSettings);
  const auto scans = Assemble(&a, WholeScan());
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].beam_time_offset_s.size(), 5040u);
  EXPECT_EQ(scans[0].beam_time_offset_s[0], 0.0f);
  EXPECT_FLOAT_EQ(scans[0].beam_time_offset_s[5039], 5039.0f / 201600);
}

TEST(ScanAssemblerTest, TheFirstScanJoinedPartWayIsNeverPublished) {
  const auto scan = WholeScan();
  // Joined at packet 5 of scan 0, then scans 1..3 whole.
  const auto stream = FollowedBy({scan.begin() + 4, scan.end()}, scan, 1, 3);
  for (bool publish_incomplete : {false, true}) {
    ScanAssembler a(kCaptureSettings, publish_incomplete);
    const auto scans = Assemble(&a, stream);
    ASSERT_EQ(scans.size(), 3u) << publish_incomplete;
    EXPECT_EQ(scans[0].sequence, 1u) << publish_incomplete;
    EXPECT_EQ(a.incomplete_scans(), 1u);
    EXPECT_EQ(a.lost_packets(), 0u) << "joining late loses nothing";
  }
}

TEST(ScanAssemblerTest, AFirstScanWhosePacketsCameOutOfOrderIsWhole) {
  auto stream = WholeScan();
  std::swap(stream[0], stream[2]);  // first seen: packet 3
  ScanAssembler a(kCaptureSettings, /*publish_incomplete=*/true);
  const auto scans = Assemble(&a, stream);
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].sequence, 0u);
  EXPECT_EQ(scans[0].acquisition_time, SensorTime(WholeScan()[0]));
  EXPECT_EQ(a.incomplete_scans(), 0u);
}

TEST(ScanAssemblerTest, PacketsScannedWithOtherSettingsAreDroppedAndCounted) {
  const auto packets = testing::ReadCapturePackets("dump_r2000_C_large.txt");
  ScanAssembler at_35_hz({35, kCaptureSamples});
  EXPECT_TRUE(Assemble(&at_35_hz, packets).empty());
  EXPECT_EQ(at_35_hz.mismatched_packets(), packets.size());
  EXPECT_EQ(at_35_hz.last_mismatch(), "scan_frequency 40000 mHz, not 35000");
  ScanAssembler at_3600({kCaptureFrequencyHz, 3600});
  EXPECT_TRUE(Assemble(&at_3600, packets).empty());
  EXPECT_EQ(at_3600.mismatched_packets(), packets.size());
  EXPECT_EQ(at_3600.last_mismatch(), "num_points_scan 5040, not 3600");
  // One packet of a scan with another increment: that packet goes, and the
  // scan cannot complete.
  auto scan = WholeScan();
  scan[6].header.angular_increment = 1000;
  ScanAssembler a(kCaptureSettings);
  EXPECT_TRUE(Assemble(&a, scan).empty());
  EXPECT_EQ(a.mismatched_packets(), 1u);
  EXPECT_EQ(a.last_mismatch(), "angular_increment 1000, not ±714.29");
  EXPECT_EQ(a.complete_scans(), 0u);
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
    so.samples_per_scan = kCaptureSamples;
    so.scan_frequency_hz = kCaptureFrequencyHz;
    so.clockwise = c.clockwise;
    so.start_angle = c.start_angle;
    ScanAssembler a(kCaptureSettings);
    const auto scans = Assemble(&a, MakeScanPackets(so, 0, 0, ranges, amplitudes));
    ASSERT_EQ(scans.size(), 1u);
    EXPECT_NEAR(scans[0].angle_increment_rad, (c.clockwise ? -2 : 2) * M_PI / 5040, 1e-9)
        << c.start_angle;
    EXPECT_NEAR(scans[0].angle_min_rad, c.angle_min_rad, 1e-6) << c.start_angle;
  }
}

class UnusableStatusTest : public ::testing::TestWithParam<uint32_t> {};

TEST_P(UnusableStatusTest, OneFlaggedPacketDropsItsWholeScan) {
  for (bool publish_incomplete : {false, true}) {
    auto flagged = WholeScan();
    flagged[9].header.status_flags = GetParam();
    ScanAssembler a(kCaptureSettings, publish_incomplete);
    const auto scans = Assemble(&a, FollowedBy(flagged, WholeScan(), 1, 1));
    ASSERT_EQ(scans.size(), 1u) << DescribeStatus(GetParam());
    EXPECT_EQ(scans[0].sequence, 1u) << "the next, clean scan";
    EXPECT_EQ(a.flagged_scans(), 1u);
    EXPECT_EQ(a.last_flagged_status(), GetParam());
    EXPECT_EQ(a.complete_scans(), 2u);
  }
}

TEST_P(UnusableStatusTest, AFlaggedPartialScanIsNotPublishedEither) {
  const auto scan = WholeScan();
  std::vector<ScanPacket> stream = scan;
  auto flagged = Later(scan, 1);
  flagged[3].header.status_flags = GetParam();
  flagged.erase(flagged.begin() + 5);  // and a packet lost
  stream.insert(stream.end(), flagged.begin(), flagged.end());
  ScanAssembler a(kCaptureSettings, /*publish_incomplete=*/true);
  for (const auto& s : Assemble(&a, FollowedBy(stream, scan, 2, 3))) EXPECT_NE(s.sequence, 1u);
  EXPECT_EQ(a.flagged_scans(), 1u);
  EXPECT_EQ(a.incomplete_scans(), 1u);
}

INSTANTIATE_TEST_SUITE_P(EachUnusableFlag, UnusableStatusTest,
                         ::testing::Values(kInvalidData, kUnstableRotation, kDeviceError,
                                           kLensContaminationError, kLowTemperatureError,
                                           kHighTemperatureError, kDeviceOverloadError,
                                           kDeviceDefect,
                                           kScanDataInfo | kNewSettings | kUnstableRotation),
                         FlagsName);

class HarmlessStatusTest : public ::testing::TestWithParam<uint32_t> {};

TEST_P(HarmlessStatusTest, ScansWithWarningsAreKeptAndCounted) {
  auto scan = WholeScan();
  scan[2].header.status_flags = GetParam();
  ScanAssembler a(kCaptureSettings);
  const auto scans = Assemble(&a, scan);
  ASSERT_EQ(scans.size(), 1u) << DescribeStatus(GetParam());
  EXPECT_EQ(a.flagged_scans(), 0u);
  const bool warning = (GetParam() & kWarningStatus) != 0;
  EXPECT_EQ(a.warned_scans(), warning ? 1u : 0u);
  EXPECT_EQ(a.warnings(), GetParam() & kWarningStatus);
  // A clean scan after it clears the warnings; the count stays.
  Assemble(&a, Later(WholeScan(), 1));
  EXPECT_EQ(a.warnings(), 0u);
  EXPECT_EQ(a.warned_scans(), warning ? 1u : 0u);
}

INSTANTIATE_TEST_SUITE_P(EachHarmlessFlag, HarmlessStatusTest,
                         ::testing::Values(kScanDataInfo | kNewSettings,
                                           kScanDataInfo | kSkippedPackets,
                                           kDeviceWarning | kLensContaminationWarning,
                                           kDeviceWarning | kLowTemperatureWarning,
                                           kDeviceWarning | kHighTemperatureWarning,
                                           kDeviceWarning | kDeviceOverloadWarning),
                         FlagsName);

// The assembler on the capture's packets: whole scans, loss, order, late
// packets, skipped scans, extreme angles and wraps.

TEST(ScanAssemblerTest, BuildsTheFullScanFromSixteenPackets) {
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

TEST(ScanAssemblerTest, LossDropsTheScanOrPublishesItWithNaN) {
  // One whole scan (packet 1 .. last) without its third packet.
  std::vector<ScanPacket> lossy = WholeScan();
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

TEST(ScanAssemblerTest, PacketsOfOneScanInAnyOrder) {
  std::vector<ScanPacket> scan = WholeScan();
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

TEST(ScanAssemblerTest, APacketLateAcrossTheScanBoundaryStillCompletesItsScan) {
  const std::vector<ScanPacket> a = WholeScan();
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

TEST(ScanAssemblerTest, SkippedScansCountAsLostAndOversizedPacketsAreRejected) {
  ScanAssembler a({10, 4});
  ScanPacket p = MadeUpPacket(4, 900000);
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
TEST(ScanAssemblerTest, ExtremeAnglesDoNotOverflow) {
  ScanAssembler a({10, 2});
  ScanPacket p = MadeUpPacket(2, 1800000);
  p.header.first_angle = std::numeric_limits<int32_t>::min();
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

TEST(ScanAssemblerTest, ScanNumberWrapAndClockwiseRotation) {
  ScanAssembler a({10, 8});
  for (uint16_t scan : {uint16_t{65535}, uint16_t{0}}) {
    for (uint16_t k = 0; k < 2; ++k) {
      ScanPacket p = MadeUpPacket(8, -450000);  // clockwise, 45 degrees
      p.header.scan_number = scan;
      p.header.packet_number = static_cast<uint16_t>(k + 1);
      p.header.first_index = static_cast<uint16_t>(4 * k);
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
