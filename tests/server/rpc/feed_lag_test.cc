// A fed scan that waited in gRPC's buffers is made older by how long it
// waited; a feeder's clock never makes a scan younger.

#include "server/rpc/feed_lag.h"

#include "gtest/gtest.h"

namespace legd::rpc {
namespace {

const absl::Time kT0 = absl::FromUnixSeconds(1'700'000'000);

absl::Time At(double s) { return kT0 + absl::Seconds(s); }

TEST(FeedLagTest, AScanReadLateIsAsOldAsItWaited) {
  FeedLag lag;
  // The feeder's clock is 3 s behind legd's: a constant, it cancels.
  EXPECT_EQ(lag.Excess(At(0.00 - 3), At(0.00)), absl::ZeroDuration());
  EXPECT_EQ(lag.Excess(At(0.05 - 3), At(0.05)), absl::ZeroDuration());
  // The pipeline fell behind: scans acquired at 0.10 and 0.15 are read at
  // 0.60 (less the 1 ms a second the least lag may rise meanwhile).
  const absl::Duration first = lag.Excess(At(0.10 - 3), At(0.60));
  EXPECT_GT(first, absl::Milliseconds(499));
  EXPECT_LE(first, absl::Milliseconds(500));
  const absl::Duration second = lag.Excess(At(0.15 - 3), At(0.60));
  EXPECT_GT(second, absl::Milliseconds(449));
  EXPECT_LE(second, absl::Milliseconds(450));
}

TEST(FeedLagTest, AClockAheadOrAStepForwardNeverMakesAScanYounger) {
  FeedLag lag;
  EXPECT_EQ(lag.Excess(At(0), At(0.01)), absl::ZeroDuration());
  // The feeder's clock steps forward by 10 s: the least lag follows at once.
  EXPECT_EQ(lag.Excess(At(10.05), At(0.06)), absl::ZeroDuration());
  EXPECT_EQ(lag.Excess(At(10.10), At(0.11)), absl::ZeroDuration());
  for (int i = 0; i < 100; ++i) {
    const absl::Duration e = lag.Excess(At(10.1 + i * 0.05), At(0.11 + i * 0.05));
    EXPECT_GE(e, absl::ZeroDuration());
  }
}

TEST(FeedLagTest, DriftingClocksDoNotAgeScansWithoutBound) {
  FeedLag lag;
  // The feeder's clock runs 100 ppm slow: after an hour, 360 ms behind.
  absl::Duration worst;
  for (int i = 0; i <= 72000; ++i) {
    const double t = i * 0.05;
    worst = std::max(worst, lag.Excess(At(t * (1 - 1e-4)), At(t)));
  }
  EXPECT_LT(worst, absl::Milliseconds(1)) << "absorbed at up to 1 ms a second";
}

}  // namespace
}  // namespace legd::rpc
