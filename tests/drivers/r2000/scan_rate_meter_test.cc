// The scan rate from arrivals, including scans that share one read's.

#include "drivers/r2000/scan_rate_meter.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

const MonoTime kT0 = MonoTime::FromEpoch(absl::Hours(1000));

TEST(ScanRateMeterTest, CountsScansPerSecondOfArrival) {
  ScanRateMeter m;
  EXPECT_EQ(m.hz(), 0);
  for (int i = 0; i < 21; ++i) m.Add(kT0 + i * absl::Milliseconds(25));
  EXPECT_NEAR(m.hz(), 40, 1e-9);
}

TEST(ScanRateMeterTest, TwoScansCompletedByOneReadDoNotDivideByZero) {
  ScanRateMeter m;
  m.Add(kT0);
  m.Add(kT0);  // the same read
  EXPECT_TRUE(std::isfinite(m.hz()));
  EXPECT_EQ(m.hz(), 0) << "no time has passed yet: no rate";
  m.Add(kT0 + absl::Milliseconds(50));
  EXPECT_NEAR(m.hz(), 40, 1e-9) << "two intervals in 50 ms";
}

TEST(ScanRateMeterTest, AWindowThatShrankToOneInstantKeepsTheLastRate) {
  ScanRateMeter m(absl::Seconds(2));
  for (int i = 0; i < 5; ++i) m.Add(kT0 + i * absl::Milliseconds(100));
  EXPECT_NEAR(m.hz(), 10, 1e-9);
  // A stall longer than the window, then a burst of scans read at once:
  // the window holds those alone, and they span no time.
  const MonoTime burst = kT0 + absl::Seconds(10);
  m.Add(burst);
  m.Add(burst);
  m.Add(burst);
  EXPECT_TRUE(std::isfinite(m.hz()));
  EXPECT_GT(m.hz(), 0);
  m.Add(burst + absl::Milliseconds(100));
  EXPECT_NEAR(m.hz(), 30, 1e-9) << "three intervals in 100 ms";
}

TEST(ScanRateMeterTest, ClearForgetsRateAndArrivals) {
  ScanRateMeter m;
  m.Add(kT0);
  m.Add(kT0 + absl::Milliseconds(25));
  EXPECT_GT(m.hz(), 0);
  m.Clear();
  EXPECT_EQ(m.hz(), 0);
  m.Add(kT0 + absl::Seconds(5));
  EXPECT_EQ(m.hz(), 0) << "one arrival after the clear is no rate";
}

}  // namespace
}  // namespace legd::r2000
