#include "base/hand_off_thread.h"

#include <vector>

#include "gtest/gtest.h"

namespace legd {
namespace {

// A consumer the test can hold: it waits while `held`.
struct Consumer {
  legd::Mutex mu;
  bool held ABSL_GUARDED_BY(mu) = false;
  bool waiting ABSL_GUARDED_BY(mu) = false;
  std::vector<int> got ABSL_GUARDED_BY(mu);
  bool Released() const ABSL_SHARED_LOCKS_REQUIRED(mu) { return !held; }
  bool Waiting() const ABSL_SHARED_LOCKS_REQUIRED(mu) { return waiting; }
  void Take(int v) {
    legd::MutexLock l(&mu);
    waiting = held;
    mu.Await(absl::Condition(this, &Consumer::Released));
    waiting = false;
    got.push_back(v);
  }
};

TEST(HandOffThreadTest, DeliversInOrderAndDrainsOnStop) {
  Consumer c;
  HandOffThread<int> t([&](int& v) { c.Take(v); });
  for (int i = 0; i < 10; ++i) t.Push(i);
  t.Stop();
  t.Push(99);  // after Stop: ignored
  legd::MutexLock l(&c.mu);
  EXPECT_EQ(c.got, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(t.dropped(), 0u);
}

// While the consumer is stuck, Push returns at once and the queue keeps
// the newest `capacity` items: the one being consumed, then the last three.
TEST(HandOffThreadTest, AStuckConsumerNeverHoldsThePusherAndTheNewestIsKept) {
  Consumer c;
  {
    legd::MutexLock l(&c.mu);
    c.held = true;
  }
  HandOffThread<int> t([&](int& v) { c.Take(v); }, /*capacity=*/3);
  t.Push(0);
  {
    legd::MutexLock l(&c.mu);
    c.mu.Await(absl::Condition(&c, &Consumer::Waiting));  // 0 is being consumed
  }
  for (int i = 1; i <= 100; ++i) t.Push(i);
  EXPECT_EQ(t.dropped(), 97u);
  {
    legd::MutexLock l(&c.mu);
    c.held = false;
  }
  t.Stop();
  legd::MutexLock l(&c.mu);
  EXPECT_EQ(c.got, (std::vector<int>{0, 98, 99, 100}));
}

}  // namespace
}  // namespace legd
