// RoboClaw packet serial: the reference's CRC vectors and the unit conversions.

#include "drivers/roboclaw/packet.h"

#include <cmath>

#include "gtest/gtest.h"
#include "tests/drivers/roboclaw/roboclaw_test_util.h"

namespace legd::roboclaw {
namespace {

using testing::Bytes;
using testing::kWriteTimeout;

TEST(RoboClawPacketTest, TheReferenceVectors) {
  const std::string check = "123456789";
  EXPECT_EQ(
      Crc16(absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(check.data()), check.size())),
      0x31C3);
  // Set a 1.0 s serial timeout.
  EXPECT_EQ(EncodeWrite(0x80, kSetSerialTimeout, Bytes({0x0A})),
            Bytes({0x80, 0x0E, 0x0A, 0xB9, 0x1F}));
  // Speed M1 = +1000, M2 = -1000.
  std::vector<uint8_t> d;
  PutU32(&d, 1000);
  PutU32(&d, static_cast<uint32_t>(-1000));
  EXPECT_EQ(EncodeWrite(0x80, kSpeedM1M2, d),
            Bytes({0x80, 0x25, 0x00, 0x00, 0x03, 0xE8, 0xFF, 0xFF, 0xFC, 0x18, 0x82, 0x90}));
  // Read both encoders: enc1 = 1234, enc2 = -5.
  const auto reply = Bytes({0x00, 0x00, 0x04, 0xD2, 0xFF, 0xFF, 0xFF, 0xFB, 0x64, 0x11});
  auto data = DecodeReadReply(0x80, kReadEncoders, reply, 8);
  ASSERT_TRUE(data.ok()) << data.status();
  EXPECT_EQ(static_cast<int32_t>(GetU32(data->data())), 1234);
  EXPECT_EQ(static_cast<int32_t>(GetU32(data->data() + 4)), -5);
  auto bad = reply;
  bad[3] ^= 1;
  EXPECT_EQ(DecodeReadReply(0x80, kReadEncoders, bad, 8).status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeReadReply(0x80, kReadEncoders, Bytes({0, 1}), 8).status().code(),
            absl::StatusCode::kDataLoss);
}

TEST(RoboClawPacketTest, UnitConversions) {
  // 1 m/s on a 0.08 m wheel, 2048 counts, 30:1.
  EXPECT_EQ(*SpeedToQpps(1.0, 0.08, 2048, 30), 122231);  // 1.98944 rev/s x 61440
  EXPECT_EQ(*SpeedToQpps(-0.5, 0.08, 2048, 30), -61115);
  // Nothing that is not a number, or does not fit 32 bits, is converted.
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e5, -1e5}) {
    EXPECT_EQ(SpeedToQpps(bad, 0.08, 2048, 30).status().code(), absl::StatusCode::kInvalidArgument)
        << bad;
  }
  EXPECT_NEAR(CountsToMetres(2048 * 30, 0.08, 2048, 30), 2 * M_PI * 0.08, 1e-12);
}

}  // namespace
}  // namespace legd::roboclaw
