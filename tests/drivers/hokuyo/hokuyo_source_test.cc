// The scan period a Hokuyo's frames carry for the motion rule: the sensor's
// own only when plausible.

#include "drivers/hokuyo/hokuyo_source.h"

#include "gtest/gtest.h"

namespace legd::hokuyo {
namespace {

SensorParameters AtRpm(int rpm) {
  SensorParameters pp;
  pp.model = "UST-10LX";
  pp.scan_rpm = rpm;
  return pp;
}

TEST(HokuyoSourceTest, ThePeriodForMotionIsTheSensorsWhenPlausible) {
  EXPECT_EQ(ScanPeriodForMotion(AtRpm(2400)), absl::Milliseconds(25));  // UST, UTM: 40 Hz
  EXPECT_EQ(ScanPeriodForMotion(AtRpm(600)), absl::Milliseconds(100));  // URG-04LX: 10 Hz
  // A sensor claiming 1 rpm would let 90 s old data drive the wheels.
  EXPECT_EQ(ScanPeriodForMotion(AtRpm(1)), absl::ZeroDuration());
  EXPECT_EQ(ScanPeriodForMotion(AtRpm(100000)), absl::ZeroDuration());
  EXPECT_EQ(ScanPeriodForMotion(AtRpm(0)), absl::ZeroDuration());
}

}  // namespace
}  // namespace legd::hokuyo
