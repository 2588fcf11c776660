// The emulated sensor's answers, command by command (§C2, §C3), a finite
// MD over a real socket, and the faults flag.

#include "drivers/hokuyo/emulator/hokuyo_emulator.h"

#include <sys/socket.h>

#include "drivers/hokuyo/emulator/hokuyo_faults_flag.h"
#include "drivers/hokuyo/scip_framer.h"
#include "drivers/net/socket.h"
#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

absl::Span<const uint8_t> Bytes(const std::string& s) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

ScipReply Parse(const std::string& block) {
  auto r = ParseScipReply(Bytes(block));
  EXPECT_TRUE(r.ok()) << r.status() << " in " << block;
  return r.ok() ? *r : ScipReply{};
}

std::unique_ptr<HokuyoEmulator> StartEmulator(HokuyoModel model = HokuyoModel::kUst10lx) {
  HokuyoEmulator::Options o;
  o.model = model;
  auto e = HokuyoEmulator::Start(o);
  EXPECT_TRUE(e.ok()) << e.status();
  return e.ok() ? std::move(*e) : nullptr;
}

TEST(HokuyoEmulatorTest, AnswersWhatADriverAsks) {
  auto emu = StartEmulator(HokuyoModel::kUtm30lxEw);
  const ScipReply pp = Parse(emu->HandleCommand("PP"));
  auto params = ParseSensorParameters(pp);
  ASSERT_TRUE(params.ok()) << params.status();
  EXPECT_EQ(params->model, "UTM-30LX-EW");
  EXPECT_EQ(params->dmin_mm, 23);
  EXPECT_EQ(params->dmax_mm, 60000);
  auto vv = ParseVersionInfo(Parse(emu->HandleCommand("VV")));
  ASSERT_TRUE(vv.ok());
  EXPECT_EQ(vv->product, "UTM-30LX-EW");
  EXPECT_TRUE(ParseKeyValues(Parse(emu->HandleCommand("II"))).ok());
  EXPECT_EQ(Parse(emu->HandleCommand("QT;tag7")).echo, "QT;tag7");
  EXPECT_EQ(Parse(emu->HandleCommand("XX")).status, "0E");
  EXPECT_EQ(Parse(emu->HandleCommand("BM")).status, "00");
  EXPECT_EQ(Parse(emu->HandleCommand("BM")).status, "02");  // already on: not a failure
}

TEST(HokuyoEmulatorTest, TimeAdjustModeRefusesQtUntilTm2) {
  auto emu = StartEmulator();
  EXPECT_EQ(Parse(emu->HandleCommand("TM1")).status, "04");
  EXPECT_EQ(Parse(emu->HandleCommand("TM0")).status, "00");
  const ScipReply tm1 = Parse(emu->HandleCommand("TM1"));
  EXPECT_EQ(tm1.status, "00");
  ASSERT_EQ(tm1.lines.size(), 1u);
  EXPECT_TRUE(DecodeScipValue(tm1.lines[0]).ok());
  EXPECT_EQ(Parse(emu->HandleCommand("QT")).status, "0E");
  EXPECT_EQ(Parse(emu->HandleCommand("TM2")).status, "00");
  EXPECT_EQ(Parse(emu->HandleCommand("QT")).status, "00");
}

TEST(HokuyoEmulatorTest, ScanCommandsWithBadFieldsGetTheirStatus) {
  auto emu = StartEmulator();
  EXPECT_EQ(Parse(emu->HandleCommand("MD00x0108001000")).status, "01");
  EXPECT_EQ(Parse(emu->HandleCommand("MD0000120001000")).status, "04");  // past AMAX
  EXPECT_EQ(Parse(emu->HandleCommand("MD0500010001000")).status, "05");
  EXPECT_FALSE(emu->streaming());
  EXPECT_EQ(Parse(emu->HandleCommand("MD0000108001000")).status, "00");
  EXPECT_TRUE(emu->streaming());
  EXPECT_EQ(Parse(emu->HandleCommand("QT")).status, "00");
  EXPECT_FALSE(emu->streaming());
}

// A finite MD: the ack, then N scans whose echoes count down N−1 … 0,
// then the stream ends (§C4).
TEST(HokuyoEmulatorTest, AFiniteMdCountsDownOverTheSocket) {
  auto emu = StartEmulator();
  auto fd = net::ConnectTcp("127.0.0.1", emu->port(), absl::Seconds(2));
  ASSERT_TRUE(fd.ok()) << fd.status();
  const std::string command = "MD0000108001003;abc\n";
  ASSERT_EQ(send(fd->get(), command.data(), command.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(command.size()));
  ScipFramer framer;
  std::vector<ScipReply> replies;
  std::string block;
  char buf[8192];
  for (absl::Time end = absl::Now() + absl::Seconds(10); replies.size() < 4 && absl::Now() < end;) {
    auto readable = net::WaitReadable(fd->get(), absl::Milliseconds(100));
    ASSERT_TRUE(readable.ok());
    if (!*readable) continue;
    const ssize_t n = recv(fd->get(), buf, sizeof(buf), 0);
    ASSERT_GT(n, 0);
    framer.Append(
        absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(buf), static_cast<size_t>(n)));
    while (framer.Next(&block)) replies.push_back(Parse(block));
  }
  ASSERT_EQ(replies.size(), 4u);
  EXPECT_EQ(replies[0].echo, "MD0000108001003;abc");
  EXPECT_EQ(replies[0].status, "00");
  ScanCommand c;
  c.scans = 3;
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(replies[i].echo, "MD00001080010" + std::string("0") + std::to_string(3 - i) + ";abc");
    auto raw = DecodeScanReply(replies[i], c);
    ASSERT_TRUE(raw.ok()) << raw.status();
    EXPECT_EQ(raw->remaining, 3 - i);
    EXPECT_NEAR(raw->distance_mm[540], 7000, 1);  // the static room's wall ahead
  }
  EXPECT_FALSE(emu->streaming());
  EXPECT_EQ(emu->stats().scans_sent, 3u);
}

TEST(HokuyoFaultsFlagTest, ParsesEveryFaultAndNamesTheBadOnes) {
  auto f = ParseHokuyoFaults(
      "split_writes,garbage=0.1,bad_checksum=0.02,error_status=0.5,error_code=0M,stall,timestamp_"
      "offset_ms=16776000");
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_TRUE(f->split_writes);
  EXPECT_TRUE(f->stall);
  EXPECT_DOUBLE_EQ(f->garbage_probability, 0.1);
  EXPECT_DOUBLE_EQ(f->bad_checksum_probability, 0.02);
  EXPECT_DOUBLE_EQ(f->error_status_probability, 0.5);
  EXPECT_EQ(f->error_status, "0M");
  EXPECT_EQ(f->timestamp_offset_ms, 16776000u);
  EXPECT_TRUE(ParseHokuyoFaults("none").ok());
  EXPECT_NE(ParseHokuyoFaults("garbage=nan").status().message().find("garbage"), std::string::npos);
  EXPECT_FALSE(ParseHokuyoFaults("error_code=99").ok());
  EXPECT_FALSE(ParseHokuyoFaults("timestamp_offset_ms=16777216").ok());
  EXPECT_NE(ParseHokuyoFaults("reboot").status().message().find("known:"), std::string::npos);
}

}  // namespace
}  // namespace legd::hokuyo
