#include "drivers/r2000/watchdog_feeder.h"

#include <atomic>

#include "absl/time/clock.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/thread_wait.h"

namespace legd::r2000 {
namespace {

// An hour: on the host's clock no feed would come within a test's bounds,
// so every feed below is the fake clock's doing.
constexpr absl::Duration kPeriod = absl::Hours(1);

using legd::testing::Eventually;
using legd::testing::Settle;

TEST(WatchdogFeederTest, FeedsOncePerPeriodOfItsClock) {
  legd::testing::FakeClock clock;
  std::atomic<int> calls{0};
  WatchdogFeeder feeder(
      kPeriod,
      [&] {
        ++calls;
        return absl::OkStatus();
      },
      &clock);
  clock.Advance(kPeriod - absl::Milliseconds(1));
  Settle();
  EXPECT_EQ(feeder.feeds(), 0);
  clock.Advance(absl::Milliseconds(1));
  ASSERT_TRUE(Eventually([&] { return feeder.feeds() == 1; }));
  clock.Advance(kPeriod);
  ASSERT_TRUE(Eventually([&] { return feeder.feeds() == 2; }));
  // A wall-clock step is no period.
  clock.StepWall(kPeriod * 5);
  Settle();
  EXPECT_EQ(feeder.feeds(), 2);
  EXPECT_EQ(calls.load(), 2);
  EXPECT_TRUE(feeder.first_error().ok());
}

// Late by periods (the host was suspended): the missed feeds are not made
// up for with a burst. The late one is followed by one more at once (the
// schedule restarts from now), then one a period later.
TEST(WatchdogFeederTest, ALateFeedIsNotMadeUpForWithABurst) {
  legd::testing::FakeClock clock;
  WatchdogFeeder feeder(
      kPeriod, [] { return absl::OkStatus(); }, &clock);
  clock.Advance(kPeriod * 4.5);
  ASSERT_TRUE(Eventually([&] { return feeder.feeds() >= 2; }));
  Settle();
  EXPECT_EQ(feeder.feeds(), 2) << "not the four missed";
  clock.Advance(kPeriod * 0.9);
  Settle();
  EXPECT_EQ(feeder.feeds(), 2);
  clock.Advance(kPeriod * 0.1);
  ASSERT_TRUE(Eventually([&] { return feeder.feeds() == 3; }));
}

TEST(WatchdogFeederTest, KeepsTheFirstFailureAndFeedsOn) {
  legd::testing::FakeClock clock;
  std::atomic<int> calls{0};
  WatchdogFeeder feeder(
      kPeriod,
      [&]() -> absl::Status {
        const int n = ++calls;
        if (n == 2) return absl::UnavailableError("first");
        if (n == 3) return absl::DeadlineExceededError("second");
        return absl::OkStatus();
      },
      &clock);
  for (int n = 1; n <= 4; ++n) {
    clock.Advance(kPeriod);
    ASSERT_TRUE(Eventually([&] { return feeder.feeds() == n; })) << n;
  }
  EXPECT_EQ(feeder.first_error(), absl::UnavailableError("first"));
}

TEST(WatchdogFeederTest, StopsAtOnceMidPeriod) {
  std::atomic<int> calls{0};
  {
    WatchdogFeeder feeder(absl::Hours(1), [&] {
      ++calls;
      return absl::OkStatus();
    });
  }  // the destructor wakes the hour-long wait on the host's clock and joins
  EXPECT_EQ(calls.load(), 0);
}

}  // namespace
}  // namespace legd::r2000
