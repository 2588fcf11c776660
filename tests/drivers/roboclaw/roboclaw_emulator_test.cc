// The emulator's conformance on raw bytes and its own serial timeout.

#include "drivers/roboclaw/roboclaw_emulator.h"

#include "drivers/roboclaw/packet.h"
#include "drivers/roboclaw/roboclaw_motors.h"
#include "drivers/roboclaw/serial_port.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/drivers/roboclaw/roboclaw_test_util.h"
#include "tests/testing/thread_wait.h"

namespace legd::roboclaw {
namespace {

using testing::Bytes;
using testing::kWriteTimeout;

TEST(RoboClawEmulatorTest, AnswersRawPacketsLikeTheDevice) {
  auto emu = RoboClawEmulator::Start();
  ASSERT_TRUE(emu.ok()) << emu.status();
  auto port = SerialPort::Open((*emu)->device(), 115200);
  ASSERT_TRUE(port.ok()) << port.status();
  // A valid write is acknowledged.
  ASSERT_TRUE(
      port->Write(Bytes({0x80, 0x25, 0x00, 0x00, 0x03, 0xE8, 0xFF, 0xFF, 0xFC, 0x18, 0x82, 0x90}),
                  kWriteTimeout)
          .ok());
  auto ack = port->Read(1, absl::Milliseconds(200));
  ASSERT_TRUE(ack.ok());
  EXPECT_EQ(*ack, Bytes({0xFF}));
  EXPECT_EQ((*emu)->wheels().target_qpps[0], 1000);
  EXPECT_EQ((*emu)->wheels().target_qpps[1], -1000);
  // A bad CRC gets no reply at all.
  ASSERT_TRUE(
      port->Write(Bytes({0x80, 0x25, 0, 0, 0, 1, 0, 0, 0, 1, 0x12, 0x34}), kWriteTimeout).ok());
  EXPECT_TRUE(port->Read(1, absl::Milliseconds(50))->empty());
  EXPECT_EQ((*emu)->wheels().bad_crc, 1u);
  // Another address is not answered either.
  absl::SleepFor(absl::Milliseconds(15));
  ASSERT_TRUE(port->Write(Bytes({0x81, 0x5A}), kWriteTimeout).ok());
  EXPECT_TRUE(port->Read(6, absl::Milliseconds(50))->empty());
  // Encoders advance with the wheel speed (first-order dynamics).
  absl::SleepFor(absl::Milliseconds(300));
  ASSERT_TRUE(port->Write(Bytes({0x80, 0x4E}), kWriteTimeout).ok());
  auto enc = port->Read(10, absl::Milliseconds(200));
  ASSERT_TRUE(enc.ok());
  auto data = DecodeReadReply(0x80, kReadEncoders, *enc, 8);
  ASSERT_TRUE(data.ok()) << data.status();
  EXPECT_GT(static_cast<int32_t>(GetU32(data->data())), 100);
  EXPECT_LT(static_cast<int32_t>(GetU32(data->data() + 4)), -100);
}

// On the device's clock (a fake one): the motors stop once no valid packet
// came for the serial timeout, and not before.
TEST(RoboClawEmulatorTest, ItsSerialTimeoutStopsTheMotors) {
  legd::testing::FakeClock clock;
  auto emu = RoboClawEmulator::Start(0x80, "", &clock);
  ASSERT_TRUE(emu.ok());
  RoboClawOptions o;
  o.device = (*emu)->device();
  o.serial_timeout_ms = 200;
  auto m = RoboClawMotors::Open(o);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*emu)->wheels().serial_timeout_ms, 200);
  ASSERT_TRUE((*m)->SetWheelSpeeds(0.5, 0.5).ok());
  EXPECT_NE((*emu)->wheels().target_qpps[0], 0);
  // The host goes quiet. The emulator's loop turns every 2 ms of real time.
  clock.Advance(absl::Milliseconds(200));
  legd::testing::Settle();
  EXPECT_FALSE((*emu)->wheels().serial_timed_out) << "at the timeout, not past it";
  EXPECT_NE((*emu)->wheels().target_qpps[0], 0);
  clock.Advance(absl::Milliseconds(1));
  EXPECT_TRUE(legd::testing::Eventually([&] { return (*emu)->wheels().serial_timed_out; },
                                        absl::Seconds(2)));
  EXPECT_EQ((*emu)->wheels().target_qpps[0], 0);
}

}  // namespace
}  // namespace legd::roboclaw
