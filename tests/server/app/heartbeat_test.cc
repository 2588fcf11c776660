#include "server/app/heartbeat.h"

#include <atomic>
#include <sstream>

#include "gtest/gtest.h"

namespace legd {
namespace {

int CountLines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST(HeartbeatTest, OneLinePerCallAndNothingAfterStop) {
  std::ostringstream out;
  std::atomic<int> calls{0};
  Heartbeat hb(
      absl::Milliseconds(5), [&] { return "beat " + std::to_string(++calls); }, &out);
  // Wait (bounded) for a few beats rather than asserting a rate.
  const absl::Time deadline = absl::Now() + absl::Seconds(30);
  while (calls.load() < 3 && absl::Now() < deadline) absl::SleepFor(absl::Milliseconds(5));
  hb.Stop();
  const int after_stop = calls.load();
  EXPECT_GE(after_stop, 3);
  EXPECT_EQ(CountLines(out.str()), after_stop);
  EXPECT_NE(out.str().find("beat 1\n"), std::string::npos);
  absl::SleepFor(absl::Milliseconds(30));
  EXPECT_EQ(calls.load(), after_stop) << "printed after Stop()";
}

TEST(HeartbeatTest, StopDoesNotWaitForThePeriod) {
  std::ostringstream out;
  const absl::Time start = absl::Now();
  {
    Heartbeat hb(
        absl::Hours(1), [] { return std::string("never"); }, &out);
  }
  // Not a speed assertion: waiting out the hour would hang the test instead.
  EXPECT_LT(absl::Now() - start, absl::Minutes(1));
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace legd
