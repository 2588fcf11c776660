// The driver against the emulator: commands and odometry, a missing ack, a
// corrupt reply, the E-stop bit, the device going away and coming back, the
// stop that preempts motion, and the roboclaw:// options.

#include "drivers/roboclaw/roboclaw_motors.h"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "drivers/roboclaw/packet.h"
#include "drivers/roboclaw/roboclaw_emulator.h"
#include "gtest/gtest.h"
#include "tests/drivers/roboclaw/roboclaw_test_util.h"

namespace legd::roboclaw {
namespace {

using testing::Bytes;
using testing::kWriteTimeout;

class RoboClawDriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto e = RoboClawEmulator::Start();
    ASSERT_TRUE(e.ok()) << e.status();
    emu_ = std::move(*e);
    RoboClawOptions o;
    o.device = emu_->device();
    o.status_every = 1;
    auto m = RoboClawMotors::Open(o);
    ASSERT_TRUE(m.ok()) << m.status();
    motors_ = std::move(*m);
  }
  std::unique_ptr<RoboClawEmulator> emu_;
  std::unique_ptr<RoboClawMotors> motors_;
};

TEST_F(RoboClawDriverTest, CommandsBothWheelsAndReadsOdometry) {
  ASSERT_TRUE(motors_->SetWheelSpeeds(0.5, -0.25).ok());
  EXPECT_EQ(emu_->wheels().target_qpps[0], *SpeedToQpps(0.5, 0.08, 2048, 30));
  EXPECT_EQ(emu_->wheels().target_qpps[1], *SpeedToQpps(-0.25, 0.08, 2048, 30));
  // The emulator turns its wheels on the wall clock, so how far they went
  // depends on how the machine schedules it; what the driver must get right
  // is reading the counts the device holds at the moment of the read.
  absl::SleepFor(absl::Milliseconds(300));
  const auto before = emu_->wheels().encoder;
  auto enc = motors_->ReadEncoders();
  const auto after = emu_->wheels().encoder;
  ASSERT_TRUE(enc.ok()) << enc.status();
  EXPECT_GT(after[0], 0) << "the left wheel turns forwards";
  EXPECT_LT(after[1], 0) << "the right wheel backwards";
  EXPECT_GE(enc->first, before[0]);
  EXPECT_LE(enc->first, after[0]);
  EXPECT_LE(enc->second, before[1]);
  EXPECT_GE(enc->second, after[1]);
  const auto origin_before = emu_->wheels().encoder;
  ASSERT_TRUE(motors_->ReadWheelTravel().ok());  // the origin
  const auto origin_after = emu_->wheels().encoder;
  absl::SleepFor(absl::Milliseconds(200));
  const auto end_before = emu_->wheels().encoder;
  auto travel = motors_->ReadWheelTravel();
  const auto end_after = emu_->wheels().encoder;
  ASSERT_TRUE(travel.ok()) << travel.status();
  // What the device counted between the two reads, in metres.
  auto metres = [](int64_t counts) { return CountsToMetres(counts, 0.08, 2048, 30); };
  EXPECT_GE(travel->left_m, metres(end_before[0] - origin_after[0]) - 1e-9);
  EXPECT_LE(travel->left_m, metres(end_after[0] - origin_before[0]) + 1e-9);
  EXPECT_LE(travel->right_m, metres(end_before[1] - origin_after[1]) + 1e-9);
  EXPECT_GE(travel->right_m, metres(end_after[1] - origin_before[1]) - 1e-9);
  EXPECT_GT(travel->left_m, 0.0);
  EXPECT_LT(travel->right_m, 0.0);
  auto v = motors_->ReadBatteryVolts();
  ASSERT_TRUE(v.ok());
  EXPECT_DOUBLE_EQ(*v, 12.1);
  EXPECT_NE(motors_->Describe().find(emu_->device()), std::string::npos);
}

TEST_F(RoboClawDriverTest, AMissingAckIsAFaultAfterTheRetries) {
  RoboClawEmulator::Faults f;
  f.drop_acks = true;
  emu_->SetFaults(f);
  const auto s = motors_->SetWheelSpeeds(0.3, 0.3);
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_NE(s.message().find("no acknowledgement"), std::string::npos) << s;
  EXPECT_NE(s.message().find("3 tries"), std::string::npos) << s;
  EXPECT_GE(emu_->wheels().valid_packets, 4u);  // serial timeout + 3 tries
}

TEST_F(RoboClawDriverTest, ACorruptReplyIsAFault) {
  RoboClawEmulator::Faults f;
  f.corrupt_replies = true;
  emu_->SetFaults(f);
  const auto enc = motors_->ReadEncoders();
  EXPECT_EQ(enc.status().code(), absl::StatusCode::kDataLoss) << enc.status();
  EXPECT_NE(enc.status().message().find("CRC"), std::string::npos);
  // With status checks on every command, a corrupt status reply fails the command.
  EXPECT_FALSE(motors_->SetWheelSpeeds(0.1, 0.1).ok());
}

TEST_F(RoboClawDriverTest, TheEStopBitStopsAndIsReported) {
  ASSERT_TRUE(motors_->SetWheelSpeeds(0.3, 0.3).ok());
  emu_->SetEStop(true);
  const auto s = motors_->SetWheelSpeeds(0.3, 0.3);
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition) << s;
  EXPECT_NE(s.message().find("E-stop"), std::string::npos) << s;
  EXPECT_EQ(emu_->wheels().target_qpps[0], 0);
}

TEST_F(RoboClawDriverTest, TheDeviceGoingAwayIsAFault) {
  emu_->Unplug();
  const auto s = motors_->SetWheelSpeeds(0.3, 0.3);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
}

// An emergency stop while a motion command is in its tries (no acks, 100
// retries: seconds of them) abandons it at once, refuses motion until a
// zero is written, and lets motion through again after.
TEST(RoboClawPreemptTest, AStopAbandonsTheMotionCommandInProgressAndHoldsMotionUntilAZero) {
  auto e = RoboClawEmulator::Start();
  ASSERT_TRUE(e.ok()) << e.status();
  RoboClawOptions o;
  o.device = (*e)->device();
  o.retries = 100;
  auto m = RoboClawMotors::Open(o);
  ASSERT_TRUE(m.ok()) << m.status();
  RoboClawEmulator::Faults f;
  f.drop_acks = true;
  (*e)->SetFaults(f);
  const uint64_t before = (*e)->wheels().valid_packets;
  absl::Status in_progress;
  std::thread command([&] { in_progress = (*m)->SetWheelSpeeds(0.3, 0.3); });
  // Bounded wait for its first try to reach the controller.
  for (int i = 0; i < 1000 && (*e)->wheels().valid_packets == before; ++i)
    absl::SleepFor(absl::Milliseconds(1));
  (*m)->Preempt();
  command.join();
  EXPECT_EQ(in_progress.code(), absl::StatusCode::kCancelled) << in_progress;
  const uint64_t tries = (*e)->wheels().valid_packets - before;
  EXPECT_GE(tries, 1u);
  EXPECT_LT(tries, 20u) << "abandoned, not tried 101 times";
  // Motion is refused without a byte sent until a zero is out.
  const absl::Status refused = (*m)->SetWheelSpeeds(0.3, 0.3);
  EXPECT_EQ(refused.code(), absl::StatusCode::kCancelled) << refused;
  EXPECT_EQ((*e)->wheels().valid_packets - before, tries);
  (*e)->SetFaults({});
  ASSERT_TRUE((*m)->SetWheelSpeeds(0, 0).ok());
  ASSERT_TRUE((*m)->SetWheelSpeeds(0.3, 0.3).ok());
  EXPECT_NE((*e)->wheels().target_qpps[0], 0);
}

// Packets the emulator has taken since `before`, once at least `n` have
// come (bounded: its thread may run late on a loaded host).
uint64_t PacketsSince(const RoboClawEmulator& emu, uint64_t before, uint64_t n) {
  for (int i = 0; i < 2000 && emu.wheels().valid_packets - before < n; ++i)
    absl::SleepFor(absl::Milliseconds(1));
  return emu.wheels().valid_packets - before;
}

// A motion command whose acknowledgement does not come is tried again
// only while the motion loop's gate leaves time for the retry to reach the
// device and be answered: past that the command is given up (ABORTED, no
// fault) rather than re-sent on data gone stale; a zero still goes through
// its tries.
TEST_F(RoboClawDriverTest, ARetryOfMotionAsksTheGateFirst) {
  RoboClawEmulator::Faults f;
  f.drop_acks = true;
  emu_->SetFaults(f);
  int asked = 0;
  // 12 bytes at the default 115200 baud, 10 bits each: a try's time on the wire.
  const absl::Duration wire = absl::Seconds(120.0 / 115200);
  // Enough left for a first try, never for a retry with its reply timeout.
  motors_->SetMotionGate([&] {
    ++asked;
    return wire + absl::Milliseconds(5);
  });
  const uint64_t before = emu_->wheels().valid_packets;
  const absl::Status s = motors_->SetWheelSpeeds(0.3, 0.3);
  EXPECT_EQ(s.code(), absl::StatusCode::kAborted) << s;
  EXPECT_NE(s.message().find("went stale"), std::string::npos) << s;
  EXPECT_EQ(asked, 2) << "asked before each try";
  EXPECT_EQ(PacketsSince(*emu_, before, 1), 1u) << "sent once, not retried";
  // Less left than the first try takes on the wire: nothing is sent.
  motors_->SetMotionGate([&] { return wire / 2; });
  EXPECT_EQ(motors_->SetWheelSpeeds(0.3, 0.3).code(), absl::StatusCode::kAborted);
  const absl::Status zero = motors_->SetWheelSpeeds(0, 0);
  EXPECT_EQ(zero.code(), absl::StatusCode::kUnavailable)
      << "a zero is tried whatever the gate: " << zero;
  EXPECT_EQ(PacketsSince(*emu_, before, 4), 4u)
      << "the zero's three tries, after the one motion try";
}

// While the wheels may run on a motion command, an encoder read gives way
// (ABORTED) once the gate leaves no time for its answer: the zero goes
// first. The status read never does: a controller whose every reply is
// corrupt must still fail the command (the fault stops the wheels).
TEST_F(RoboClawDriverTest, AnEncoderReadWhileMovingGivesWayToTheZero) {
  int open_for = 0;  // the gate's answers that leave a second, from now on
  motors_->SetMotionGate(
      [&open_for] { return open_for-- > 0 ? absl::Seconds(1) : absl::ZeroDuration(); });
  open_for = 1;  // the write's check; shut for the status read (status_every = 1)
  ASSERT_TRUE(motors_->SetWheelSpeeds(0.3, 0.3).ok()) << "the status read was made";
  EXPECT_NE(emu_->wheels().target_qpps[0], 0);
  const auto travel = motors_->ReadWheelTravel();
  EXPECT_EQ(travel.status().code(), absl::StatusCode::kAborted) << travel.status();
  // With 30 ms left, room for the read's ~1 ms on the wire: it is made.
  motors_->SetMotionGate([] { return absl::Milliseconds(30); });
  EXPECT_TRUE(motors_->ReadWheelTravel().ok());
  motors_->SetMotionGate([] { return absl::Microseconds(500); });
  EXPECT_EQ(motors_->ReadWheelTravel().status().code(), absl::StatusCode::kAborted)
      << "less than its wire time";
  motors_->SetMotionGate(
      [&open_for] { return open_for-- > 0 ? absl::Seconds(1) : absl::ZeroDuration(); });
  RoboClawEmulator::Faults f;
  f.corrupt_replies = true;
  emu_->SetFaults(f);
  open_for = 1;
  EXPECT_EQ(motors_->SetWheelSpeeds(0.3, 0.3).code(), absl::StatusCode::kDataLoss)
      << "a corrupt status fails the command, gate shut or not";
  emu_->SetFaults({});
  ASSERT_TRUE(motors_->SetWheelSpeeds(0, 0).ok());
  EXPECT_EQ(emu_->wheels().target_qpps[0], 0);
  EXPECT_TRUE(motors_->ReadWheelTravel().ok()) << "stopped: reads go on whatever the gate";
}

TEST(RoboClawReconnectTest, ARepluggedControllerIsReopenedThroughItsLink) {
  char tmpl[] = "/tmp/legd-roboclaw-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string link = std::string(tmpl) + "/by-id";
  auto emu = RoboClawEmulator::Start(0x80, link);
  ASSERT_TRUE(emu.ok()) << emu.status();
  RoboClawOptions o;
  o.device = link;
  o.serial_timeout_ms = 300;
  auto motors = RoboClawMotors::Open(o);
  ASSERT_TRUE(motors.ok()) << motors.status();
  ASSERT_TRUE((*motors)->SetWheelSpeeds(0.2, 0.2).ok());

  (*emu)->Unplug();
  const auto gone = (*motors)->SetWheelSpeeds(0.2, 0.2);
  EXPECT_EQ(gone.code(), absl::StatusCode::kUnavailable) << gone;
  EXPECT_NE(gone.message().find("gone"), std::string::npos) << gone;
  // Still away: the same error, without touching the device each call.
  EXPECT_EQ((*motors)->SetWheelSpeeds(0, 0).code(), absl::StatusCode::kUnavailable);

  ASSERT_TRUE((*emu)->Replug().ok());
  // Reopened within the one-second retry period (bounded wait, not a speed
  // claim), serial timeout set again on the new port.
  absl::Status s;
  for (int i = 0; i < 300; ++i) {
    s = (*motors)->SetWheelSpeeds(0.2, 0.2);
    if (s.ok()) break;
    absl::SleepFor(absl::Milliseconds(10));
  }
  EXPECT_TRUE(s.ok()) << s;
  EXPECT_EQ((*emu)->wheels().serial_timeout_ms, 300);
  EXPECT_GT((*emu)->wheels().last_commanded_qpps[0], 0);
  emu->reset();
  EXPECT_FALSE(std::filesystem::exists(link)) << "the emulator removes its link";
  std::filesystem::remove_all(tmpl);
}

TEST(RoboClawOptionsTest, UriKeysAndErrors) {
  auto u = ParseSourceUri("roboclaw:///dev/ttyACM0?baud=38400&address=129&wheel_radius_m=0.1");
  ASSERT_TRUE(u.ok());
  auto o = RoboClawOptionsFromUri(*u);
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->device, "/dev/ttyACM0");
  EXPECT_EQ(o->baud, 38400);
  EXPECT_EQ(o->address, 129);
  EXPECT_DOUBLE_EQ(o->wheel_radius_m, 0.1);
  EXPECT_FALSE(RoboClawOptionsFromUri(*ParseSourceUri("roboclaw:///dev/x?address=5")).ok());
  EXPECT_FALSE(RoboClawOptionsFromUri(*ParseSourceUri("roboclaw:///dev/x?colour=red")).ok());
  // NaN and infinities pass "v < lo || v > hi"; every range check refuses them.
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e999"}) {
    for (const char* key :
         {"wheel_radius_m", "gear_ratio", "counts_per_rev", "baud", "serial_timeout_ms"}) {
      auto uri = ParseSourceUri(absl::StrCat("roboclaw:///dev/x?", key, "=", bad));
      ASSERT_TRUE(uri.ok());
      EXPECT_EQ(RoboClawOptionsFromUri(*uri).status().code(), absl::StatusCode::kInvalidArgument)
          << key << "=" << bad;
    }
  }
  RoboClawOptions missing;
  missing.device = "/dev/no-such-roboclaw";
  EXPECT_EQ(RoboClawMotors::Open(missing).status().code(), absl::StatusCode::kNotFound);
  RoboClawOptions bad_baud;
  bad_baud.device = "/dev/null";
  bad_baud.baud = 12345;
  EXPECT_EQ(RoboClawMotors::Open(bad_baud).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace legd::roboclaw
