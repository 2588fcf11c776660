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
  if (!testing::Eventually([&] { return sink.entered() == 1; })) {
    sink.Release();  // else the encoder's destructor waits for ever
    FAIL() << "the encoder never printed";
  }
  encoder.Submit(Frame(2));
  encoder.Submit(Frame(3));
  encoder.Submit(Frame(4));
  EXPECT_EQ(replaced.load(), 2) << "2 and 3 never printed";
  sink.Release();
  ASSERT_TRUE(testing::Eventually([&] { return sink.printed().size() == 2; }));
  EXPECT_EQ(sink.printed(), (std::vector<std::string>{"1", "4"}));
}

// Destruction waits for the sink call in progress to return.
TEST(FrameEncoderTest, DestructionWaitsForTheFrameInProgress) {
  HeldSink sink;
  std::atomic<bool> released{false};
  std::thread release;
  {
    FrameEncoder encoder([&](std::string j) { sink(std::move(j)); }, [] {});
    sink.Hold();
    encoder.Submit(Frame(1));
    if (!testing::Eventually([&] { return sink.entered() == 1; })) {
      sink.Release();
      FAIL() << "the encoder never printed";
    }
    release = std::thread([&] {
      absl::SleepFor(absl::Milliseconds(20));  // the destructor below is waiting by now
      released = true;
      sink.Release();
    });
  }
  EXPECT_TRUE(released.load()) << "the destructor returned while the sink was held";
  release.join();
  ASSERT_FALSE(sink.printed().empty());
  EXPECT_EQ(sink.printed()[0], "1");
}

}  // namespace
}  // namespace legd::web
