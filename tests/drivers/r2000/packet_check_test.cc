// Packets checked against the negotiated settings, on the real captures and
// on their fields changed one at a time.

#include "drivers/r2000/packet_check.h"

#include <cmath>
#include <limits>

#include "drivers/r2000/scan_settings.h"
#include "gtest/gtest.h"
#include "tests/drivers/r2000/r2000_capture.h"

namespace legd::r2000 {
namespace {

using testing::kCaptureSettings;
using testing::ReadCapturePackets;

constexpr int kCaptureFrequencyHz = kCaptureSettings.scan_frequency_hz;
constexpr int kCaptureSamples = kCaptureSettings.samples_per_scan;

TEST(PacketCheckTest, EveryPacketOfTheRealCapturesMatchesItsSettings) {
  for (const char* name : {"dump_r2000_C_large.txt", "dump_r2000_C.txt"}) {
    const auto packets = ReadCapturePackets(name);
    ASSERT_FALSE(packets.empty()) << name;
    for (const ScanPacket& p : packets) {
      // What the sensor sends: the set frequency in mHz, the full scan, and
      // 360° / 5040 = 714.2857 rounded to 714.
      EXPECT_EQ(p.header.scan_frequency_mhz, 40000u);
      EXPECT_EQ(p.header.num_points_scan, 5040);
      EXPECT_EQ(p.header.angular_increment, 714);
      EXPECT_EQ(CheckPacket(p.header, kCaptureSettings), PacketCheck::kMatches) << name;
    }
  }
}

TEST(PacketCheckTest, AnyOtherFrequencyOrPointCountIsAMismatch) {
  const PacketHeader h = ReadCapturePackets("dump_r2000_C.txt").at(0).header;
  EXPECT_EQ(CheckPacket(h, {35, kCaptureSamples}), PacketCheck::kScanFrequency);
  EXPECT_EQ(CheckPacket(h, {kCaptureFrequencyHz, 3600}), PacketCheck::kPointsPerScan);
  PacketHeader off = h;
  off.scan_frequency_mhz = 40001;  // exactly the set value, never near it
  EXPECT_EQ(CheckPacket(off, kCaptureSettings), PacketCheck::kScanFrequency);
  off = h;
  off.num_points_scan = 5039;
  EXPECT_EQ(CheckPacket(off, kCaptureSettings), PacketCheck::kPointsPerScan);
}

TEST(PacketCheckTest, TheIncrementMayBeRoundedEitherWayAndPointEitherWay) {
  PacketHeader h = ReadCapturePackets("dump_r2000_C.txt").at(0).header;
  for (int32_t inc : {714, 715, -714, -715}) {
    h.angular_increment = inc;
    EXPECT_EQ(CheckPacket(h, kCaptureSettings), PacketCheck::kMatches) << inc;
  }
  for (int32_t inc : {713, 716, -713, 0, 1000, std::numeric_limits<int32_t>::min(),
                      std::numeric_limits<int32_t>::max()}) {
    h.angular_increment = inc;
    EXPECT_EQ(CheckPacket(h, kCaptureSettings), PacketCheck::kAngularIncrement) << inc;
  }
  // Where 360° divides evenly there is no rounding to allow.
  h.scan_frequency_mhz = 35000;
  h.num_points_scan = 3600;
  for (int32_t inc : {1000, -1000}) {
    h.angular_increment = inc;
    EXPECT_EQ(CheckPacket(h, {35, 3600}), PacketCheck::kMatches) << inc;
  }
  for (int32_t inc : {999, 1001}) {
    h.angular_increment = inc;
    EXPECT_EQ(CheckPacket(h, {35, 3600}), PacketCheck::kAngularIncrement) << inc;
  }
}

// Whatever the device's rounding of 360° / samples (down as 714.29 → 714,
// or to the nearest as the emulator does), every allowed sample count passes.
TEST(PacketCheckTest, EveryAllowedSampleCountPassesWithEitherRounding) {
  for (int samples : AllowedSamplesPerScan()) {
    PacketHeader h;
    h.scan_frequency_mhz = 10000;
    h.num_points_scan = static_cast<uint16_t>(samples);
    const double exact = 3600000.0 / samples;
    for (double rounded : {std::floor(exact), std::round(exact), std::ceil(exact)}) {
      h.angular_increment = static_cast<int32_t>(rounded);
      EXPECT_EQ(CheckPacket(h, {10, samples}), PacketCheck::kMatches) << samples << " " << rounded;
    }
  }
}

TEST(PacketCheckTest, TheMismatchIsDescribed) {
  PacketHeader h = ReadCapturePackets("dump_r2000_C.txt").at(0).header;
  EXPECT_EQ(DescribeMismatch(CheckPacket(h, {50, kCaptureSamples}), h, {50, kCaptureSamples}),
            "scan_frequency 40000 mHz, not 50000");
  EXPECT_EQ(DescribeMismatch(PacketCheck::kPointsPerScan, h, {40, 3600}),
            "num_points_scan 5040, not 3600");
  h.angular_increment = 1000;
  EXPECT_EQ(DescribeMismatch(CheckPacket(h, kCaptureSettings), h, kCaptureSettings),
            "angular_increment 1000, not ±714.29");
  EXPECT_EQ(DescribeMismatch(PacketCheck::kMatches, h, kCaptureSettings), "");
}

TEST(PacketCheckTest, TheBeamIntervalIsTheNegotiatedOne) {
  // 4.96 µs at 40 Hz x 5040 (§A9.6); the capture's packets, 332 beams
  // apart, are 1.6466 ms apart.
  EXPECT_DOUBLE_EQ(kCaptureSettings.beam_interval_s(), 1.0 / 201600);
  const auto packets = ReadCapturePackets("dump_r2000_C_large.txt");
  EXPECT_NEAR(packets[1].header.timestamp_s() - packets[0].header.timestamp_s(),
              332 * kCaptureSettings.beam_interval_s(), 2e-5);
  EXPECT_EQ((NegotiatedSettings{0, 5040}.beam_interval_s()), 0);
  EXPECT_EQ((NegotiatedSettings{40, 0}.beam_interval_s()), 0);
}

}  // namespace
}  // namespace legd::r2000
