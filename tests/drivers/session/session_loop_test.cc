// The reconnect loop: back-off doubling to its maximum, starting over after
// a session that delivered, and a stop that ends the wait at once.

#include "drivers/session/session_loop.h"

#include <atomic>
#include <thread>
#include <vector>

#include "base/clock.h"
#include "gtest/gtest.h"

namespace legd::session {
namespace {

TEST(SessionLoopTest, BacksOffAndStartsOverAfterProgress) {
  SessionLoop loop(absl::Milliseconds(10), absl::Milliseconds(40));
  std::vector<MonoTime> starts;
  int n = 0;
  uint64_t scans = 0;
  loop.Run(
      [&] {
        starts.push_back(RealClock::SteadyNow());
        ++n;
        if (n == 6) loop.RequestStop();
        if (n == 4) ++scans;  // the fourth session streamed
        return absl::UnavailableError("gone");
      },
      [&] { return scans; }, [](const absl::Status& s) { EXPECT_TRUE(absl::IsUnavailable(s)); });
  ASSERT_EQ(starts.size(), 6u);
  EXPECT_EQ(loop.sessions(), 6u);
  // Waits of at least 10, 20, 40, 40 ms; then 10 again after the session
  // that progressed. Lower bounds only: a loaded machine only adds.
  const absl::Duration expected[] = {absl::Milliseconds(10), absl::Milliseconds(20),
                                     absl::Milliseconds(40), absl::Milliseconds(10),
                                     absl::Milliseconds(20)};
  for (size_t i = 0; i < 5; ++i) EXPECT_GE(starts[i + 1] - starts[i], expected[i]) << i;
}

TEST(SessionLoopTest, AStopEndsTheWait) {
  SessionLoop loop(absl::Hours(1), absl::Hours(1));
  std::atomic<int> sessions{0};
  std::thread t([&] {
    loop.Run(
        [&] {
          ++sessions;
          return absl::OkStatus();
        },
        [] { return uint64_t{0}; }, [](const absl::Status&) {});
  });
  while (sessions == 0) absl::SleepFor(absl::Milliseconds(5));
  absl::SleepFor(absl::Milliseconds(20));  // now waiting out the hour
  loop.RequestStop();
  t.join();  // would take an hour if the wait ignored the stop
  EXPECT_EQ(sessions, 1);
}

}  // namespace
}  // namespace legd::session
