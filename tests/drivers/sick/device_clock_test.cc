// The device's µs counters mapped onto the host: the smallest delay wins,
// the 2^32 wrap moves nothing, and a scan's start maps through the offset
// its transmission gave.

#include "drivers/sick/device_clock.h"

#include "gtest/gtest.h"

namespace legd::sick {
namespace {

const absl::Time kHost0 = absl::FromUnixSeconds(1'700'000'000);

// Device times go through double seconds: equal to within a microsecond.
void ExpectNear(absl::Time a, absl::Time b) {
  EXPECT_LT(absl::AbsDuration(a - b), absl::Microseconds(1));
}

TEST(DeviceClockTest, TheSmallestDelayIsTheOffset) {
  DeviceClock c;
  EXPECT_EQ(c.ToHost(5, kHost0), kHost0) << "the fallback before any telegram";
  // Telegrams every 40 ms, 2 ms late, every fifth 0.5 ms late.
  for (int i = 0; i < 100; ++i) {
    const absl::Duration delay = i % 5 == 0 ? absl::Microseconds(500) : absl::Milliseconds(2);
    c.Observe(1'000'000 + i * 40'000, kHost0 + absl::Milliseconds(40 * i) + delay);
  }
  // Device µs 1 000 000 is host kHost0 + 0.5 ms; a scan start 40 853 µs
  // before a transmission maps that far before it.
  ExpectNear(c.ToHost(1'000'000, kHost0), kHost0 + absl::Microseconds(500));
  ExpectNear(c.ToHost(1'000'000 - 40'853, kHost0), kHost0 + absl::Microseconds(500 - 40'853));
}

TEST(DeviceClockTest, TheWrapMovesNothing) {
  DeviceClock c;
  // Starting 1 s before the counter wraps at 2^32 µs (71.6 min).
  const uint32_t start = 0xFFFFFFFFu - 1'000'000;
  for (int i = 0; i < 50; ++i) {
    c.Observe(start + static_cast<uint32_t>(i * 40'000),
              kHost0 + absl::Milliseconds(40 * i) + absl::Milliseconds(1));
  }
  // 2 s after the start the counter reads about 1 s past 0.
  const uint32_t after = start + 2'000'000u;
  EXPECT_LT(after, 2'000'000u) << "the counter wrapped";
  ExpectNear(c.ToHost(after, kHost0), kHost0 + absl::Seconds(2) + absl::Milliseconds(1));
  // And a scan that started before the wrap, transmitted after it.
  ExpectNear(c.ToHost(start + 1'000'000u - 10, kHost0),
             kHost0 + absl::Seconds(1) + absl::Milliseconds(1) - absl::Microseconds(10));
}

TEST(DeviceClockTest, AStepBackIsFollowed) {
  DeviceClock c;
  for (int i = 0; i < 50; ++i)
    c.Observe(500'000'000 + i * 40'000, kHost0 + absl::Milliseconds(40 * i));
  // The device restarts its counter (a reboot within one session).
  for (int i = 50; i < 60; ++i) {
    c.Observe(static_cast<uint32_t>((i - 50) * 40'000), kHost0 + absl::Milliseconds(40 * i));
  }
  ExpectNear(c.ToHost(40'000 * 9, kHost0), kHost0 + absl::Milliseconds(40 * 59));
}

}  // namespace
}  // namespace legd::sick
