#include "base/mutex.h"

#include <atomic>
#include <thread>

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd {
namespace {

TEST(MutexTest, AwaitReturnsAtOnceWhenTheConditionHolds) {
  Mutex mu;
  bool ready = true;
  MutexLock l(&mu);
  EXPECT_TRUE(mu.AwaitWithTimeout(absl::Condition(&ready), absl::ZeroDuration()));
}

TEST(MutexTest, AwaitGivesUpAtTheDeadlineWithTheLockHeld) {
  Mutex mu;
  bool ready = false;
  MutexLock l(&mu);
  const absl::Time start = absl::Now();
  EXPECT_FALSE(mu.AwaitWithTimeout(absl::Condition(&ready), absl::Milliseconds(50)));
  EXPECT_GE(absl::Now() - start, absl::Milliseconds(50));
  // Still held: a second thread cannot take it until this scope ends.
  std::atomic<bool> taken{false};
  std::thread other([&] {
    MutexLock l2(&mu);
    taken = true;
  });
  absl::SleepFor(absl::Milliseconds(20));
  EXPECT_FALSE(taken);
  mu.Unlock();
  other.join();
  mu.Lock();  // for l's destructor
  EXPECT_TRUE(taken);
}

TEST(MutexTest, ReleasingTheLockWakesAWaiterWhoseConditionNowHolds) {
  Mutex mu;
  bool ready = false;
  std::thread setter([&] {
    absl::SleepFor(absl::Milliseconds(30));
    MutexLock l(&mu);
    ready = true;
  });
  {
    MutexLock l(&mu);
    // Far beyond the setter's 30 ms: woken by its unlock, not the timeout.
    const absl::Time start = absl::Now();
    EXPECT_TRUE(mu.AwaitWithTimeout(absl::Condition(&ready), absl::Seconds(30)));
    EXPECT_LT(absl::Now() - start, absl::Seconds(10));
  }
  setter.join();
}

TEST(MutexTest, AnInfiniteDeadlineWaitsForTheCondition) {
  Mutex mu;
  int stage = 0;
  std::thread setter([&] {
    for (int i = 0; i < 3; ++i) {
      absl::SleepFor(absl::Milliseconds(5));
      MutexLock l(&mu);
      ++stage;  // wakes the waiter twice for nothing, then with the condition
    }
  });
  {
    MutexLock l(&mu);
    mu.Await(absl::Condition(
        +[](int* s) { return *s == 3; }, &stage));
    EXPECT_EQ(stage, 3);
  }
  setter.join();
}

// A thread that changes state and then waits (releasing the lock by
// waiting, not by Unlock) wakes a waiter whose condition it satisfied, as
// absl::Mutex does.
TEST(MutexTest, StartingToWaitWakesAWaiterWhoseConditionNowHolds) {
  Mutex mu;
  bool first_waiting = false, second_done = false;
  std::thread first([&] {
    MutexLock l(&mu);
    first_waiting = true;
    mu.Await(absl::Condition(&second_done));
  });
  {
    MutexLock l(&mu);
    const absl::Time start = absl::Now();
    EXPECT_TRUE(mu.AwaitWithTimeout(absl::Condition(&first_waiting), absl::Seconds(30)));
    EXPECT_LT(absl::Now() - start, absl::Seconds(10));
    second_done = true;
  }
  first.join();
}

TEST(MutexTest, ADeadlineInThePastOnlyEvaluatesTheCondition) {
  Mutex mu;
  bool ready = false;
  MutexLock l(&mu);
  EXPECT_FALSE(mu.AwaitUntil(absl::Condition(&ready), RealClock::SteadyNow() - absl::Hours(1)));
  ready = true;
  EXPECT_TRUE(mu.AwaitUntil(absl::Condition(&ready), RealClock::SteadyNow() - absl::Hours(1)));
}

TEST(MutexTest, AMonotonicDeadlineIsWaitedFor) {
  Mutex mu;
  bool ready = false;
  MutexLock l(&mu);
  const MonoTime start = RealClock::SteadyNow();
  EXPECT_FALSE(mu.AwaitUntil(absl::Condition(&ready), start + absl::Milliseconds(20)));
  EXPECT_GE(RealClock::SteadyNow() - start, absl::Milliseconds(20));
  // Far ahead is forever, not an overflow: another thread's change ends it.
  std::thread t([&] {
    MutexLock l2(&mu);
    ready = true;
  });
  EXPECT_TRUE(
      mu.AwaitUntil(absl::Condition(&ready), MonoTime::FromEpoch(absl::InfiniteDuration())));
  t.join();
}

// A deadline on a clock that does not follow the host's (a test's): the
// wait ends when that clock passes it, however little real time went by,
// or when the condition holds; the host's clock waits as AwaitUntil does.
TEST(MutexTest, ADeadlineOnAnotherClockEndsWhenThatClockPassesIt) {
  testing::FakeClock clock;
  EXPECT_FALSE(clock.follows_host());
  EXPECT_TRUE(HostClock().follows_host());
  Mutex mu;
  bool ready = false;
  MutexLock l(&mu);
  const MonoTime deadline = clock.Monotonic() + absl::Hours(1);
  std::thread advance([&] {
    absl::SleepFor(absl::Milliseconds(5));
    clock.Advance(absl::Minutes(59));
    absl::SleepFor(absl::Milliseconds(5));
    clock.Advance(absl::Minutes(1));
  });
  EXPECT_FALSE(mu.AwaitUntil(absl::Condition(&ready), deadline, clock));
  EXPECT_GE(clock.Monotonic(), deadline) << "not before the fake clock got there";
  advance.join();
  std::thread set([&] {
    MutexLock l2(&mu);
    ready = true;
  });
  EXPECT_TRUE(mu.AwaitUntil(absl::Condition(&ready), clock.Monotonic() + absl::Hours(1), clock));
  set.join();
  // On the host's clock: a real deadline.
  ready = false;
  const MonoTime start = RealClock::SteadyNow();
  EXPECT_FALSE(mu.AwaitUntil(absl::Condition(&ready), start + absl::Milliseconds(20), HostClock()));
  EXPECT_GE(RealClock::SteadyNow() - start, absl::Milliseconds(20));
}

}  // namespace
}  // namespace legd
