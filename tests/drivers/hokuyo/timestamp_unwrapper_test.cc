// The 24-bit millisecond clock across its wrap and its resets (§C6).

#include "drivers/hokuyo/timestamp_unwrapper.h"

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

TEST(TimestampUnwrapperTest, CountsOnAcrossTheWrap) {
  TimestampUnwrapper u;
  EXPECT_EQ(u.Unwrap(16777200), 16777200);
  EXPECT_EQ(u.Unwrap(16777215), 16777215);
  EXPECT_EQ(u.Unwrap(9), 16777216 + 9);  // 25 ms after 16777200
  EXPECT_EQ(u.Unwrap(34), 16777216 + 34);
}

TEST(TimestampUnwrapperTest, AResetGoesBackInsteadOfHoursForward) {
  TimestampUnwrapper u;
  EXPECT_EQ(u.Unwrap(5000000), 5000000);
  EXPECT_EQ(u.Unwrap(0), 0);  // RS: the clock is zeroed
  EXPECT_EQ(u.Unwrap(25), 25);
}

TEST(TimestampUnwrapperTest, HighBitsAreIgnored) {
  TimestampUnwrapper u;
  EXPECT_EQ(u.Unwrap(0xFF000010), 16);
  u.Reset();
  EXPECT_EQ(u.Unwrap(100), 100);
}

}  // namespace
}  // namespace legd::hokuyo
