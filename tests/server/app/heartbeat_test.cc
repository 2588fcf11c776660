#include "server/app/heartbeat.h"

#include <atomic>
#include <sstream>

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/thread_wait.h"

namespace legd::app {
namespace {

int CountLines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

// An hour: on the host's clock no line would come within a test's bounds.
constexpr absl::Duration kPeriod = absl::Hours(1);

// The heartbeat on a fake clock: a line is due when the clock says so,
// whatever real time passes.
class HeartbeatTest : public ::testing::Test {
 protected:
  // Waits (bounded, real time) until `n` lines were made.
  bool WaitForCalls(int n) {
    return legd::testing::Eventually([&] { return calls_.load() >= n; });
  }
  static void Settle() { legd::testing::Settle(); }

  legd::testing::FakeClock clock_;
  std::ostringstream out_;
  std::atomic<int> calls_{0};
  Heartbeat hb_{kPeriod, [this] { return "beat " + std::to_string(++calls_); }, &out_, &clock_};
};

TEST_F(HeartbeatTest, OneLineEachPeriodOfItsClock) {
  Settle();
  EXPECT_EQ(calls_.load(), 0) << "no line before the first period";
  clock_.Advance(kPeriod - absl::Milliseconds(1));
  Settle();
  EXPECT_EQ(calls_.load(), 0);
  clock_.Advance(absl::Milliseconds(1));
  ASSERT_TRUE(WaitForCalls(1));
  clock_.Advance(kPeriod);
  ASSERT_TRUE(WaitForCalls(2));
  hb_.Stop();
  EXPECT_EQ(calls_.load(), 2);
  EXPECT_EQ(CountLines(out_.str()), 2);
  EXPECT_NE(out_.str().find("beat 1\nbeat 2\n"), std::string::npos) << out_.str();
}

TEST_F(HeartbeatTest, ABacklogIsNotCaughtUpAndTheWallClockDoesNotCount) {
  clock_.StepWall(absl::Hours(1));
  Settle();
  EXPECT_EQ(calls_.load(), 0) << "a step of the wall clock is no period";
  // 3.5 periods at once (the host was suspended): one line, the next a
  // whole period after it.
  clock_.Advance(kPeriod * 3.5);
  ASSERT_TRUE(WaitForCalls(1));
  Settle();
  EXPECT_EQ(calls_.load(), 1);
  clock_.Advance(kPeriod * 0.9);
  Settle();
  EXPECT_EQ(calls_.load(), 1);
  clock_.Advance(kPeriod * 0.1);
  ASSERT_TRUE(WaitForCalls(2));
  hb_.Stop();
  EXPECT_EQ(calls_.load(), 2);
}

TEST_F(HeartbeatTest, NothingAfterStop) {
  clock_.Advance(kPeriod);
  ASSERT_TRUE(WaitForCalls(1));
  hb_.Stop();
  clock_.Advance(kPeriod * 10);
  Settle();
  EXPECT_EQ(calls_.load(), 1) << "printed after Stop()";
  EXPECT_EQ(CountLines(out_.str()), 1);
}

// Fixed rate: a line that takes long to make (here 0.3 periods of the
// clock) does not push the next one back.
TEST(HeartbeatFixedRateTest, ASlowLineDoesNotShiftTheNext) {
  legd::testing::FakeClock clock;
  std::ostringstream out;
  std::atomic<int> calls{0};
  Heartbeat hb(
      kPeriod,
      [&] {
        clock.Advance(kPeriod * 0.3);
        return "beat " + std::to_string(++calls);
      },
      &out, &clock);
  clock.Advance(kPeriod);
  legd::testing::Eventually([&] { return calls.load() >= 1; });
  ASSERT_EQ(calls.load(), 1);
  clock.Advance(kPeriod * 0.7);  // 2 periods since the start
  legd::testing::Eventually([&] { return calls.load() >= 2; });
  EXPECT_EQ(calls.load(), 2) << "due at 2 periods, not 2.3";
  hb.Stop();
}

TEST(HeartbeatRealClockTest, StopDoesNotWaitForThePeriod) {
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
}  // namespace legd::app
