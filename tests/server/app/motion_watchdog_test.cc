#include "server/app/motion_watchdog.h"

#include <atomic>

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/thread_wait.h"

namespace legd::app {
namespace {

// Checks every hour of the fake clock, silent after two: on the host's
// clock nothing would happen within a test's bounds.
constexpr absl::Duration kTimeout = absl::Hours(4);
constexpr absl::Duration kPeriod = absl::Hours(1);  // kTimeout / 4

// Waits (bounded, real time) until `count` reaches `n`: the watchdog's own
// thread acts on the clock.
bool WaitForCount(const std::atomic<int>& count, int n) {
  return testing::Eventually([&] { return count.load() >= n; });
}

using testing::Settle;

TEST(MotionWatchdogTest, TheLoopIsAliveUpToHalfTheTimeoutAfterItsLastTurn) {
  testing::FakeClock clock;
  MotionWatchdog watchdog(
      absl::Hours(2), [] {}, &clock);
  EXPECT_EQ(watchdog.ping_every(), absl::Minutes(30));
  EXPECT_EQ(watchdog.max_silence(), absl::Hours(1));
  const MonoTime t = clock.Monotonic();
  EXPECT_FALSE(watchdog.LoopAlive(t)) << "no turn yet: a loop that never started is not alive";
  watchdog.Alive(t);
  EXPECT_TRUE(watchdog.LoopAlive(t));
  EXPECT_TRUE(watchdog.LoopAlive(t + absl::Hours(1)));
  EXPECT_FALSE(watchdog.LoopAlive(t + absl::Hours(1) + absl::Nanoseconds(1)));
  watchdog.Alive(t + absl::Hours(3));
  EXPECT_TRUE(watchdog.LoopAlive(t + absl::Hours(4)));
  EXPECT_FALSE(watchdog.LoopAlive(t + absl::Hours(5)));
  // Shutting down, the loop's end is no hang.
  watchdog.ShuttingDown();
  EXPECT_TRUE(watchdog.LoopAlive(t + absl::Hours(100)));
}

TEST(MotionWatchdogTest, PingsWhileTheLoopTurnsAndStopsWhenItHangs) {
  testing::FakeClock clock;
  std::atomic<int> pings{0};
  const MonoTime t0 = clock.Monotonic();
  MotionWatchdog watchdog(
      kTimeout, [&] { ++pings; }, &clock);
  ASSERT_EQ(watchdog.ping_every(), kPeriod);
  Settle();
  EXPECT_EQ(pings.load(), 0) << "not before the first turn";
  watchdog.Alive(t0);
  clock.Advance(kPeriod);
  ASSERT_TRUE(WaitForCount(pings, 1));
  clock.Advance(kPeriod);  // the last turn two periods ago: the most silence allowed
  ASSERT_TRUE(WaitForCount(pings, 2));
  // The loop stops turning: past the silence, no keep-alive.
  clock.Advance(kPeriod);
  Settle();
  EXPECT_EQ(pings.load(), 2) << "pinged for a loop that stopped turning";
  // It turns again: the keep-alives resume, and there was none in between.
  watchdog.Alive(clock.Monotonic());
  clock.Advance(kPeriod);
  ASSERT_TRUE(WaitForCount(pings, 3));
  Settle();
  EXPECT_EQ(pings.load(), 3);
  watchdog.Stop();
  clock.Advance(kPeriod * 5);
  Settle();
  EXPECT_EQ(pings.load(), 3) << "pinged after Stop()";
}

TEST(MotionWatchdogTest, ShuttingDownKeepsPingingUntilStop) {
  testing::FakeClock clock;
  std::atomic<int> pings{0};
  MotionWatchdog watchdog(
      kTimeout, [&] { ++pings; }, &clock);
  watchdog.Alive(clock.Monotonic());
  clock.Advance(kPeriod);
  ASSERT_TRUE(WaitForCount(pings, 1));
  watchdog.ShuttingDown();
  // The motion loop has ended long ago, by design: a keep-alive every period.
  for (int n = 2; n <= 5; ++n) {
    clock.Advance(kPeriod);
    ASSERT_TRUE(WaitForCount(pings, n)) << n;
  }
}

// On the host's clock (the daemon's): the wait sleeps on it, and Stop wakes it.
TEST(MotionWatchdogTest, StopDoesNotWaitForThePeriod) {
  const absl::Time start = absl::Now();
  {
    MotionWatchdog watchdog(
        absl::Hours(4), [] {}, &HostClock());
  }
  // Not a speed assertion: waiting out the hour would hang the test instead.
  EXPECT_LT(absl::Now() - start, absl::Minutes(1));
}

}  // namespace
}  // namespace legd::app
