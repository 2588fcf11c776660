#include "server/web/frame_encoder.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/thread_wait.h"

namespace legd::web {
namespace {

v1::ViewFrame Frame(uint64_t scan_sequence) {
  v1::ViewFrame f;
  f.set_scan_sequence(scan_sequence);
  return f;
}

// A sink that records what it printed and can be held inside a call.
class HeldSink {
 public:
  void operator()(std::string json) {
    std::unique_lock<std::mutex> l(mu_);
    ++entered_;
    cv_.wait(l, [&] { return !held_; });
    printed_.push_back(nlohmann::json::parse(json)["scan_sequence"].get<std::string>());
  }
  void Hold() {
    std::lock_guard<std::mutex> l(mu_);
    held_ = true;
  }
  void Release() {
    {
      std::lock_guard<std::mutex> l(mu_);
      held_ = false;
    }
    cv_.notify_all();
  }
  int entered() {
    std::lock_guard<std::mutex> l(mu_);
    return entered_;
  }
  std::vector<std::string> printed() {
    std::lock_guard<std::mutex> l(mu_);
    return printed_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool held_ = false;
  int entered_ = 0;
  std::vector<std::string> printed_;
};

TEST(FrameEncoderTest, PrintsEachFrameAsItsJson) {
  HeldSink sink;
  std::atomic<int> replaced{0};
  FrameEncoder encoder([&](std::string j) { sink(std::move(j)); }, [&] { ++replaced; });
  encoder.Submit(Frame(1));
  ASSERT_TRUE(testing::Eventually([&] { return sink.printed().size() == 1; }));
  encoder.Submit(Frame(2));
  ASSERT_TRUE(testing::Eventually([&] { return sink.printed().size() == 2; }));
  EXPECT_EQ(sink.printed(), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(replaced.load(), 0);
}

// While one frame is being printed, the newest of those that came meanwhile
// is printed next; the ones it replaced are counted.
TEST(FrameEncoderTest, NewestWinsWhileBusy) {
  HeldSink sink;
  std::atomic<int> replaced{0};
  FrameEncoder encoder([&](std::string j) { sink(std::move(j)); }, [&] { ++replaced; });
  sink.Hold();
  encoder.Submit(Frame(1));
  ASSERT_TRUE(testing::Eventually([&] { return sink.entered() == 1; }));
  encoder.Submit(Frame(2));
  encoder.Submit(Frame(3));
  encoder.Submit(Frame(4));
  EXPECT_EQ(replaced.load(), 2) << "2 and 3 never printed";
  sink.Release();
  ASSERT_TRUE(testing::Eventually([&] { return sink.printed().size() == 2; }));
  EXPECT_EQ(sink.printed(), (std::vector<std::string>{"1", "4"}));
}

// Destruction waits for the sink call in progress, and after it the sink
// is never called again.
TEST(FrameEncoderTest, StopsAfterTheFrameInProgress) {
  HeldSink sink;
  std::thread release;
  {
    FrameEncoder encoder([&](std::string j) { sink(std::move(j)); }, [] {});
    sink.Hold();
    encoder.Submit(Frame(1));
    ASSERT_TRUE(testing::Eventually([&] { return sink.entered() == 1; }));
    encoder.Submit(Frame(2));
    release = std::thread([&] {
      absl::SleepFor(absl::Milliseconds(20));  // most often, the destructor waits by now
      sink.Release();
    });
  }
  release.join();
  const std::vector<std::string> printed = sink.printed();
  ASSERT_FALSE(printed.empty());
  EXPECT_EQ(printed[0], "1") << "the frame in progress was finished";
  const int entered = sink.entered();
  testing::Settle();
  EXPECT_EQ(sink.entered(), entered) << "nothing printed after destruction";
}

}  // namespace
}  // namespace legd::web
