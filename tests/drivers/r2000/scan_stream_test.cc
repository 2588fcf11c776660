// Bytes to scans as the live driver reads them, on the real capture.

#include "drivers/r2000/scan_stream.h"

#include <algorithm>
#include <random>
#include <vector>

#include "drivers/r2000/emulator/packet_generator.h"
#include "gtest/gtest.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

using testing::kCaptureSettings;
using testing::ReadCapture;
const absl::Time kWall = absl::FromUnixSeconds(1'700'000'000);

std::vector<uint8_t> Concatenated(const std::vector<std::vector<uint8_t>>& packets) {
  std::vector<uint8_t> all;
  for (const auto& p : packets) all.insert(all.end(), p.begin(), p.end());
  return all;
}

TEST(ScanStreamTest, TheCaptureInAnyPiecesGivesItsWholeScan) {
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  const auto bytes = Concatenated(raw);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    ScanStream stream(kCaptureSettings, /*publish_incomplete=*/false);
    std::vector<LaserScan> scans;
    std::uniform_int_distribution<size_t> piece(1, 5000);
    for (size_t at = 0; at < bytes.size();) {
      const size_t n = std::min(piece(rng), bytes.size() - at);
      stream.Add(absl::MakeConstSpan(bytes.data() + at, n), kWall,
                 [&](LaserScan s) { scans.push_back(std::move(s)); });
      at += n;
    }
    ASSERT_EQ(scans.size(), 1u) << "scan 0 whole; scan 1 has 4 of its 16 packets";
    EXPECT_EQ(scans[0].ranges_m.size(), 5040u);
    const ScanStream::Counters c = stream.counters();
    EXPECT_EQ(c.packets, raw.size());
    EXPECT_EQ(c.invalid_packets + c.mismatched_packets + c.flagged_scans + c.resyncs, 0u);
  }
}

TEST(ScanStreamTest, ScanTimeIsTheFirstBeamOnTheHostsWallClock) {
  // Each packet read 2 ms after its first point was measured, by a host
  // whose clock reads kWall at the capture's first point.
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  const auto packets = testing::ReadCapturePackets("dump_r2000_C_large.txt");
  const double t0 = packets[0].header.timestamp_s();
  ScanStream stream(kCaptureSettings, false);
  std::vector<LaserScan> scans;
  for (size_t i = 0; i < raw.size(); ++i) {
    const absl::Time read =
        kWall + absl::Seconds(packets[i].header.timestamp_s() - t0) + absl::Milliseconds(2);
    stream.Add(raw[i], read, [&](LaserScan s) { scans.push_back(std::move(s)); });
  }
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_LT(absl::AbsDuration(scans[0].acquisition_time - (kWall + absl::Milliseconds(2))),
            absl::Microseconds(1));
}

TEST(ScanStreamTest, PacketsOfOtherSettingsAndGarbageAreCounted) {
  const auto raw = ReadCapture("dump_r2000_C_large.txt");
  ScanStream at_50_hz({50, kCaptureSettings.samples_per_scan}, false);
  int scans = 0;
  const auto count = [&](LaserScan) { ++scans; };
  at_50_hz.Add(Concatenated(raw), kWall, count);
  EXPECT_EQ(scans, 0);
  EXPECT_EQ(at_50_hz.counters().mismatched_packets, raw.size());
  EXPECT_EQ(at_50_hz.last_mismatch(), "scan_frequency 40000 mHz, not 50000");

  ScanStream stream(kCaptureSettings, false);
  const std::vector<uint8_t> junk = {1, 2, 3, 0x5C, 0xA2, 0x43, 7};
  stream.Add(junk, kWall, count);
  stream.Add(raw[0], kWall, count);
  EXPECT_EQ(stream.counters().resyncs, 1u);
  EXPECT_EQ(stream.counters().packets, 1u);
  EXPECT_EQ(stream.counters().invalid_packets, 0u);
}

TEST(ScanStreamTest, FlagsAndWarningsReadByName) {
  auto packets = testing::ReadCapturePackets("dump_r2000_C_large.txt");
  packets.resize(16);
  packets[4].header.status_flags = kDeviceError | kHighTemperatureError;
  ScanStream stream(kCaptureSettings, false);
  int scans = 0;
  const auto add = [&](const ScanPacket& p) {
    const std::string b = EncodeScanPacket(p);
    stream.Add(absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(b.data()), b.size()), kWall,
               [&](LaserScan) { ++scans; });
  };
  for (const auto& p : packets) add(p);
  EXPECT_EQ(scans, 0);
  EXPECT_EQ(stream.counters().flagged_scans, 1u);
  EXPECT_EQ(stream.last_flagged(), "high_temperature_error");
  EXPECT_EQ(stream.warnings(), "");
  for (auto& p : packets) {
    p.header.scan_number = 1;
    p.header.status_flags = kDeviceWarning | kLensContaminationWarning;
    add(p);
  }
  EXPECT_EQ(scans, 1);
  EXPECT_EQ(stream.counters().warned_scans, 1u);
  EXPECT_EQ(stream.warnings(), "lens_contamination_warning");
}

// Scans at 20 Hz of 900 beams (three packets each), packets read 1 ms
// after their first point, the sensor's clock stepping by `step_s` from
// the second packet of scan 3 on: every scan keeps its host time, 50 ms
// after the one before, whichever side of the step its packets fall.
std::vector<absl::Time> ScanTimesAcrossASensorClockStep(double step_s) {
  ScanOutputSettings out;
  out.samples_per_scan = 900;
  out.scan_frequency_hz = 20;
  const std::vector<float> ranges(900, 2.0f), amplitudes(900, 100.0f);
  ScanStream stream({20, 900}, /*publish_incomplete=*/false);
  std::vector<absl::Time> times;
  const uint64_t sensor_start = uint64_t{3'900'000'000} << 32;  // an NTP time
  for (int scan = 0; scan < 6; ++scan) {
    const double sensor_s = scan * 0.05;
    auto packets = MakeScanPackets(out, static_cast<uint16_t>(scan),
                                   sensor_start + static_cast<uint64_t>(sensor_s * 4294967296.0),
                                   ranges, amplitudes);
    EXPECT_EQ(packets.size(), 3u);
    for (size_t k = 0; k < packets.size(); ++k) {
      const double beam_s = packets[k].header.first_index / (20.0 * 900);
      const absl::Time read = kWall + absl::Seconds(sensor_s + beam_s) + absl::Milliseconds(1);
      if (scan > 3 || (scan == 3 && k >= 1)) {
        packets[k].header.timestamp_raw +=
            static_cast<uint64_t>(static_cast<int64_t>(step_s * 4294967296.0));
      }
      const std::string bytes = EncodeScanPacket(packets[k]);
      stream.Add(absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()),
                 read, [&](LaserScan s) { times.push_back(s.acquisition_time); });
    }
  }
  return times;
}

TEST(ScanStreamTest, AScanAcrossASensorClockStepKeepsItsHostTime) {
  for (double step_s : {1000.0, -3600.0}) {
    SCOPED_TRACE(step_s);
    const std::vector<absl::Time> times = ScanTimesAcrossASensorClockStep(step_s);
    ASSERT_EQ(times.size(), 6u);
    for (size_t i = 0; i < times.size(); ++i) {
      EXPECT_LT(absl::AbsDuration(times[i] - (kWall + absl::Milliseconds(50 * i + 1))),
                absl::Microseconds(10))
          << "scan " << i;
    }
  }
}

TEST(ScanStreamTest, CountersAddUp) {
  ScanStream::Counters a, b;
  a.packets = 1;
  a.flagged_scans = 2;
  b.packets = 10;
  b.mismatched_packets = 3;
  b.resyncs = 4;
  const ScanStream::Counters c = a + b;
  EXPECT_EQ(c.packets, 11u);
  EXPECT_EQ(c.flagged_scans, 2u);
  EXPECT_EQ(c.mismatched_packets, 3u);
  EXPECT_EQ(c.resyncs, 4u);
}

}  // namespace
}  // namespace legd::r2000
