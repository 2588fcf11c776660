// One session's byte stream to scans: scans and answers interleaved, the
// device's error status, lost telegrams and stamps from the device clock.

#include "drivers/sick/sick_scan_stream.h"

#include "drivers/sick/cola_writer.h"
#include "drivers/sick/emulator/sick_emulator.h"
#include "gtest/gtest.h"
#include "tests/drivers/sick/sick_capture.h"

namespace legd::sick {
namespace {

using testing::Bytes;

const absl::Time kWall0 = absl::FromUnixSeconds(1'700'000'000);

LmdScanData Scan(uint16_t counter, uint32_t tx_us, uint8_t status = 0) {
  LmdScanData d;
  d.telegram_counter = counter;
  d.scan_counter = counter;
  d.device_status[1] = status;
  d.time_of_transmission_us = tx_us;
  d.time_since_startup_us = tx_us - 40'000;
  d.scan_frequency = 2500;
  d.measurement_frequency = 540;
  d.channels16.push_back({"DIST1", 1.0f, 0.0f, -50000, 1667, {1000, 2000, 0}});
  return d;
}

TEST(SickScanStreamTest, ScansAndAnswersInterleaved) {
  for (Dialect dialect : {Dialect::kColaA, Dialect::kColaB}) {
    SickScanStream stream(dialect, {});
    std::string bytes = FrameTelegram(dialect, EncodeLmdScanData(dialect, Scan(1, 1'000'000)));
    bytes += FrameTelegram(dialect, ColaWriter(dialect, "sAN", "Run").U8(1).payload());
    bytes += FrameTelegram(dialect, EncodeLmdScanData(dialect, Scan(2, 1'040'000)));
    std::vector<LaserScan> scans;
    std::vector<Telegram> others;
    stream.Add(
        Bytes(bytes), kWall0, [&](LaserScan s) { scans.push_back(std::move(s)); },
        [&](const Telegram& t) { others.push_back(t); });
    ASSERT_EQ(scans.size(), 2u) << DialectName(dialect);
    ASSERT_EQ(others.size(), 1u);
    EXPECT_EQ(others[0].name, "Run");
    EXPECT_EQ(scans[1].sequence, 2u);
    EXPECT_FLOAT_EQ(scans[0].ranges_m[1], 2.0f);
    // Both arrived at kWall0: the second's transmission (1.04 s) maps to
    // it, and its start 40 ms before.
    EXPECT_LT(absl::AbsDuration(scans[1].acquisition_time - (kWall0 - absl::Milliseconds(40))),
              absl::Microseconds(1));
    EXPECT_EQ(stream.counters().scans, 2u);
    EXPECT_EQ(stream.counters().lost_scans, 0u);
  }
}

TEST(SickScanStreamTest, AnErrorStatusIsNoScanAndGapsAreCounted) {
  const Dialect b = Dialect::kColaB;
  SickScanStream stream(b, {});
  std::string bytes = FrameTelegram(b, EncodeLmdScanData(b, Scan(1, 1'000'000)));
  bytes += FrameTelegram(b, EncodeLmdScanData(b, Scan(2, 1'040'000, /*status=*/1)));
  bytes += FrameTelegram(b, EncodeLmdScanData(b, Scan(5, 1'160'000, /*status=*/2)));  // 3, 4 lost
  int scans = 0;
  stream.Add(
      Bytes(bytes), kWall0, [&](LaserScan) { ++scans; }, nullptr);
  EXPECT_EQ(scans, 2);
  const auto c = stream.counters();
  EXPECT_EQ(c.error_scans, 1u);
  EXPECT_EQ(c.warning_scans, 1u);
  EXPECT_EQ(c.lost_scans, 2u);
  EXPECT_EQ(stream.last_status(), "00 02");
}

TEST(SickScanStreamTest, TheRealTelegramInPiecesAfterGarbage) {
  SickScanStream stream(Dialect::kColaB, {});
  const std::string bytes = "garbage" + testing::Lms511Frame() + testing::Lms511Frame();
  int scans = 0;
  for (size_t at = 0; at < bytes.size(); at += 100) {
    stream.Add(
        Bytes(bytes.substr(at, 100)), kWall0,
        [&](LaserScan s) {
          EXPECT_EQ(s.ranges_m.size(), 1141u);
          ++scans;
        },
        nullptr);
  }
  EXPECT_EQ(scans, 2);
  EXPECT_EQ(stream.counters().resyncs, 1u);
}

TEST(SickScanStreamTest, UndecodableTelegramsAreCounted) {
  const Dialect a = Dialect::kColaA;
  SickScanStream stream(a, {});
  stream.Add(
      Bytes(FrameTelegram(a, std::string("sSN LMDscandata 1 1 zz")) +
            FrameTelegram(a, std::string("xyz"))),
      kWall0, [](LaserScan) { FAIL(); }, nullptr);
  EXPECT_EQ(stream.counters().invalid_telegrams, 2u);
  EXPECT_FALSE(stream.last_invalid().empty());
}

}  // namespace
}  // namespace legd::sick
