#include "server/app/motion_watchdog.h"

#include <atomic>

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd {
namespace {

constexpr absl::Duration kTimeout = absl::Milliseconds(40);  // pings every 10 ms of real time

// Waits (bounded, real time) until `count` reaches `n`.
bool WaitForCount(const std::atomic<int>& count, int n) {
  const absl::Time deadline = absl::Now() + absl::Seconds(20);
  while (count.load() < n && absl::Now() < deadline) absl::SleepFor(absl::Milliseconds(1));
  return count.load() >= n;
}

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
  MotionWatchdog watchdog(
      kTimeout, [&] { ++pings; }, &clock);
  // Not before the first turn.
  absl::SleepFor(5 * watchdog.ping_every());
  EXPECT_EQ(pings.load(), 0);
  watchdog.Alive(clock.Monotonic());
  ASSERT_TRUE(WaitForCount(pings, 3));
  // The loop stops turning: past the silence, no more keep-alives (one
  // decided just before the step may still land; then none).
  clock.Advance(watchdog.max_silence() + absl::Milliseconds(1));
  absl::SleepFor(5 * watchdog.ping_every());
  const int after_hang = pings.load();
  absl::SleepFor(5 * watchdog.ping_every());
  EXPECT_EQ(pings.load(), after_hang) << "kept pinging for a loop that stopped turning";
  // It turns again: the keep-alives resume.
  watchdog.Alive(clock.Monotonic());
  EXPECT_TRUE(WaitForCount(pings, after_hang + 2));
  watchdog.Stop();
  const int after_stop = pings.load();
  absl::SleepFor(5 * watchdog.ping_every());
  EXPECT_EQ(pings.load(), after_stop) << "pinged after Stop()";
}

TEST(MotionWatchdogTest, ShuttingDownKeepsPingingUntilStop) {
  testing::FakeClock clock;
  std::atomic<int> pings{0};
  MotionWatchdog watchdog(
      kTimeout, [&] { ++pings; }, &clock);
  watchdog.Alive(clock.Monotonic());
  ASSERT_TRUE(WaitForCount(pings, 1));
  watchdog.ShuttingDown();
  // The motion loop has ended long ago, by design.
  clock.Advance(absl::Hours(1));
  const int at_shutdown = pings.load();
  EXPECT_TRUE(WaitForCount(pings, at_shutdown + 3));
}

TEST(MotionWatchdogTest, StopDoesNotWaitForThePeriod) {
  testing::FakeClock clock;
  const absl::Time start = absl::Now();
  {
    MotionWatchdog watchdog(
        absl::Hours(4), [] {}, &clock);
  }
  // Not a speed assertion: waiting out the hour would hang the test instead.
  EXPECT_LT(absl::Now() - start, absl::Minutes(1));
}

}  // namespace
}  // namespace legd
