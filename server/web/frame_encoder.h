#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "legd/v1/live_view.pb.h"

namespace legd::web {

// Prints the live view's frames as JSON (ViewFrameJson) on a thread of its
// own, once per frame for every browser, and hands each to `sink`. The scan
// thread only moves a message in: printing an R2000 scan's frame takes
// about 0.5 ms (docs/performance.md), building it about 15 µs. Newest
// wins: a frame still waiting when the next comes is replaced, and
// `on_replaced` is called for it. A frame that cannot be printed (a string
// that is not UTF-8) is skipped.
class FrameEncoder {
 public:
  using Sink = std::function<void(std::string json)>;
  FrameEncoder(Sink sink, std::function<void()> on_replaced);
  // Finishes the frame being printed (its sink call included); a frame
  // still waiting may be dropped. The sink is not called after it returns.
  ~FrameEncoder();
  FrameEncoder(const FrameEncoder&) = delete;
  FrameEncoder& operator=(const FrameEncoder&) = delete;

  void Submit(v1::ViewFrame frame);

 private:
  void Run();

  const Sink sink_;
  const std::function<void()> on_replaced_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::optional<v1::ViewFrame> waiting_;  // guarded by mu_
  bool stopping_ = false;                 // guarded by mu_
  std::thread thread_;                    // last: it uses the members above
};

}  // namespace legd::web
