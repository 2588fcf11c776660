// The host's clock places a CLOCK_REALTIME stamp (the kernel's stamps of
// received packets) on its monotonic clock, and refuses stamps a wall-clock
// step has made meaningless.

#include "base/clock.h"

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd {
namespace {

TEST(ClockTest, TheHostsClockPlacesARecentRealtimeStampOnItsMonotonicClock) {
  RealClock clock;
  const MonoTime before = RealClock::SteadyNow();
  const std::optional<MonoTime> placed =
      clock.MonotonicOfRealtime(absl::Now() - absl::Milliseconds(10));
  const MonoTime after = RealClock::SteadyNow();
  ASSERT_TRUE(placed.has_value());
  EXPECT_LE(*placed, after - absl::Milliseconds(10));
  EXPECT_GE(*placed, before - absl::Milliseconds(10) - (after - before) - absl::Milliseconds(1));
}

TEST(ClockTest, AStampFromTheFutureOrOverASecondOldIsNotPlaced) {
  RealClock clock;
  EXPECT_FALSE(clock.MonotonicOfRealtime(absl::Now() + absl::Seconds(1)).has_value());
  EXPECT_FALSE(clock.MonotonicOfRealtime(absl::Now() - absl::Seconds(2)).has_value());
}

TEST(ClockTest, AFakeClockPlacesNoRealtimeStamp) {
  testing::FakeClock clock;
  EXPECT_FALSE(clock.MonotonicOfRealtime(clock.Now()).has_value());
  EXPECT_FALSE(clock.MonotonicOfRealtime(absl::Now()).has_value());
}

}  // namespace
}  // namespace legd
