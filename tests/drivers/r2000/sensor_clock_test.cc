// The sensor's clock mapped onto the host's: the smallest delay wins, and
// a step of the sensor's clock either way is followed at once.

#include "drivers/r2000/sensor_clock.h"

#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

const absl::Time kHost0 = absl::FromUnixSeconds(1'700'000'000);

// Packets every 25 ms, the sensor's clock at `sensor0` when the host's is at
// kHost0, each arriving 2 ms late (every fifth 0.5 ms late).
void Feed(SensorClock* c, double sensor0, double from_s, double to_s) {
  for (double t = from_s; t < to_s; t += 0.025) {
    const double delay = static_cast<int>(t / 0.025) % 5 == 0 ? 0.0005 : 0.002;
    c->Observe(sensor0 + t, kHost0 + absl::Seconds(t + delay));
  }
}

TEST(SensorClockTest, TheSmallestDelayIsTheOffset) {
  SensorClock c;
  EXPECT_EQ(c.ToHost(5, kHost0), kHost0) << "the fallback before any packet";
  Feed(&c, 100, 0, 3);
  EXPECT_NEAR(absl::ToDoubleSeconds(c.ToHost(101, kHost0) - kHost0), 1.0005, 1e-6);
}

TEST(SensorClockTest, ASensorClockSteppedBackIsFollowedAtOnce) {
  SensorClock c;
  Feed(&c, 5000, 0, 3);
  // The sensor's clock is set an hour back: its stamps map to the host's
  // time of the packet, not an hour before it.
  Feed(&c, 5000 - 3600, 3, 3.1);
  EXPECT_NEAR(absl::ToDoubleSeconds(c.ToHost(5000 - 3600 + 3.05, kHost0) - kHost0), 3.05 + 0.0005,
              0.002);
}

TEST(SensorClockTest, ASensorClockSteppedForwardIsFollowedAtOnce) {
  SensorClock c;
  Feed(&c, 5000, 0, 3);
  Feed(&c, 5000 + 1000, 3, 3.1);
  EXPECT_NEAR(absl::ToDoubleSeconds(c.ToHost(5000 + 1000 + 3.05, kHost0) - kHost0), 3.05 + 0.0005,
              0.002);
}

TEST(SensorClockTest, LatencyIsNotAStep) {
  SensorClock c;
  Feed(&c, 100, 0, 3);
  // A burst of packets 0.8 s late (a stalled network) moves nothing.
  for (int i = 0; i < 10; ++i)
    c.Observe(100 + 3 + 0.025 * i, kHost0 + absl::Seconds(3.8 + 0.025 * i));
  EXPECT_NEAR(absl::ToDoubleSeconds(c.ToHost(104, kHost0) - kHost0), 4.0005, 1e-6);
}

}  // namespace
}  // namespace legd::r2000
