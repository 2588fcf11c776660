// One session's bytes to scans: pieces of any size, garbage, refused
// replies by kind, and the sensor's clock across its wrap and a reset,
// mapped onto host time.

#include "drivers/hokuyo/hokuyo_stream.h"

#include <cmath>
#include <random>

#include "drivers/hokuyo/emulator/hokuyo_emulator.h"
#include "drivers/hokuyo/emulator/scan_reply_renderer.h"
#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

const absl::Time kT0 = absl::FromUnixSeconds(1'700'000'000);

absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

class HokuyoStreamTest : public ::testing::Test {
 protected:
  // Scan n: every distance 1000 + n mm, intensity 7.
  std::string Scan(int n, uint32_t ts, const std::string& status = "99") const {
    const std::vector<uint32_t> d(command.values(), static_cast<uint32_t>(1000 + n)),
        e(command.values(), 7);
    return EncodeScipReply(MakeScanReply(command, "", 0, ts, d, e, status));
  }
  // Feeds `bytes` as if they arrived `at` after kT0.
  void Feed(HokuyoStream* s, const std::string& bytes, absl::Duration at) {
    s->Add(Bytes(bytes), kT0 + at, [&](LaserScan scan) { scans.push_back(std::move(scan)); });
  }

  SensorParameters params = ModelParameters(HokuyoModel::kUst10lx);
  ScanCommand command;
  std::vector<LaserScan> scans;
};

TEST_F(HokuyoStreamTest, RandomPiecesGiveEveryScanStampedOnTheHost) {
  command.intensities = true;
  HokuyoStream stream(params, command);
  Feed(&stream, EncodeScipReply({command.Text(), "00", {}}), absl::ZeroDuration());  // the ack
  std::mt19937 rng(1);
  for (int n = 0; n < 40; ++n) {
    // Every piece of scan n arrives 5 ms after it was measured: a constant
    // delay, so the mapping is exact.
    const std::string bytes = Scan(n, static_cast<uint32_t>(1000 + 25 * n));
    for (size_t at = 0; at < bytes.size();) {
      const size_t len = std::min<size_t>(bytes.size() - at, 1 + rng() % 1500);
      Feed(&stream, bytes.substr(at, len), absl::Milliseconds(5 + 25 * n));
      at += len;
    }
  }
  ASSERT_EQ(scans.size(), 40u);
  const HokuyoStream::Counters c = stream.counters();
  EXPECT_EQ(c.scans, 40u);
  EXPECT_EQ(c.other_replies, 1u);  // the ack
  EXPECT_EQ(c.errors(), 0u);
  EXPECT_EQ(c.timestamp_gaps, 0u);
  for (size_t n = 0; n < scans.size(); ++n) {
    EXPECT_EQ(scans[n].sequence, n);
    ASSERT_EQ(scans[n].ranges_m.size(), 1081u);
    EXPECT_FLOAT_EQ(scans[n].ranges_m[500], (1000 + n) / 1000.0f);
    EXPECT_FLOAT_EQ(scans[n].intensities[500], 7.0f);
    EXPECT_EQ(scans[n].acquisition_time, kT0 + absl::Milliseconds(5 + 25 * static_cast<double>(n)));
  }
}

TEST_F(HokuyoStreamTest, TheClockWrapsWithoutAJump) {
  HokuyoStream stream(params, command);
  for (int n = 0; n < 10; ++n) {
    const uint32_t ts = (16777100u + 25u * static_cast<uint32_t>(n)) & 0xFFFFFF;
    Feed(&stream, Scan(n, ts), absl::Milliseconds(5 + 25 * n));
  }
  ASSERT_EQ(scans.size(), 10u);
  for (size_t n = 1; n < scans.size(); ++n) {
    EXPECT_NEAR(
        absl::ToDoubleMilliseconds(scans[n].acquisition_time - scans[n - 1].acquisition_time), 25,
        1e-6)
        << n;
  }
  EXPECT_EQ(stream.counters().clock_resets, 0u);
  EXPECT_EQ(stream.counters().timestamp_gaps, 0u);
  EXPECT_EQ(stream.last_timestamp_ms(), (16777100u + 225u) & 0xFFFFFF);
}

TEST_F(HokuyoStreamTest, AResetClockIsMappedAfreshAndAGapIsCounted) {
  HokuyoStream stream(params, command);
  Feed(&stream, Scan(0, 500000), absl::Milliseconds(5));
  Feed(&stream, Scan(1, 500025), absl::Milliseconds(30));
  Feed(&stream, Scan(2, 100), absl::Milliseconds(55));   // RS: the clock went back 500 s
  Feed(&stream, Scan(3, 200), absl::Milliseconds(155));  // three scans missing
  ASSERT_EQ(scans.size(), 4u);
  EXPECT_EQ(stream.counters().clock_resets, 1u);
  EXPECT_EQ(stream.counters().timestamp_gaps, 1u);
  // Stamped near their arrival, not 500 s in the past.
  EXPECT_LT(absl::AbsDuration(scans[2].acquisition_time - (kT0 + absl::Milliseconds(55))),
            absl::Milliseconds(1));
  EXPECT_NEAR(absl::ToDoubleMilliseconds(scans[3].acquisition_time - scans[2].acquisition_time),
              100, 1e-6);
}

TEST_F(HokuyoStreamTest, GarbageIsCutOutAndCountedApartFromErrors) {
  HokuyoStream stream(params, command);
  std::string bytes = "JUNKJUNK\n\n";                 // a junk block
  bytes += std::string("\x01\xfe\x7f") + Scan(0, 0);  // binary junk before an echo
  bytes += "xyz" + Scan(1, 25);                       // printable junk glued to it
  bytes += EncodeScipReply({"QT", "00", {}});         // not ours
  Feed(&stream, bytes, absl::Milliseconds(60));
  ASSERT_EQ(scans.size(), 2u);
  const HokuyoStream::Counters c = stream.counters();
  EXPECT_EQ(c.junk_blocks, 1u);
  EXPECT_EQ(c.resyncs, 2u);
  EXPECT_EQ(c.other_replies, 1u);
  EXPECT_EQ(c.errors(), 0u);
  EXPECT_TRUE(stream.last_error().empty()) << stream.last_error();
}

TEST_F(HokuyoStreamTest, RefusedRepliesAreCountedByKind) {
  HokuyoStream stream(params, command);
  std::string bad = Scan(0, 0);
  bad[bad.size() - 3] = bad[bad.size() - 3] == '0' ? '1' : '0';  // the last line's sum
  Feed(&stream, bad, absl::Milliseconds(5));
  EXPECT_EQ(stream.counters().bad_replies, 1u);
  EXPECT_NE(stream.last_error().find("bad checksum"), std::string::npos) << stream.last_error();
  Feed(&stream, Scan(1, 25, "50"), absl::Milliseconds(30));
  EXPECT_EQ(stream.counters().error_status, 1u);
  EXPECT_NE(stream.last_error().find("status 50"), std::string::npos) << stream.last_error();
  Feed(&stream, Scan(2, 50, "0M"), absl::Milliseconds(55));
  EXPECT_EQ(stream.counters().unstable, 1u);
  EXPECT_EQ(stream.counters().errors(), 2u);
  ScanCommand other = command;
  other.cluster = 2;  // a reply of another command is not ours
  Feed(&stream,
       EncodeScipReply(
           MakeScanReply(other, "", 0, 75, std::vector<uint32_t>(other.values(), 1000), {})),
       absl::Milliseconds(80));
  EXPECT_EQ(stream.counters().other_replies, 1u);
  EXPECT_TRUE(scans.empty());
}

}  // namespace
}  // namespace legd::hokuyo
