#include "server/web/frame_encoder.h"

#include <utility>

#include "server/web/view_frame.h"

namespace legd::web {

FrameEncoder::FrameEncoder(Sink sink, std::function<void()> on_replaced)
    : sink_(std::move(sink)), on_replaced_(std::move(on_replaced)), thread_([this] { Run(); }) {}

FrameEncoder::~FrameEncoder() {
  {
    std::lock_guard<std::mutex> l(mu_);
    stopping_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

void FrameEncoder::Submit(v1::ViewFrame frame) {
  bool replaced;
  {
    std::lock_guard<std::mutex> l(mu_);
    replaced = waiting_.has_value();
    waiting_ = std::move(frame);
  }
  cv_.notify_one();
  if (replaced) on_replaced_();
}

void FrameEncoder::Run() {
  while (true) {
    v1::ViewFrame frame;
    {
      std::unique_lock<std::mutex> l(mu_);
      cv_.wait(l, [&] { return stopping_ || waiting_.has_value(); });
      if (stopping_) return;
      frame = std::move(*waiting_);
      waiting_.reset();
    }
    std::string json = ViewFrameJson(frame);
    if (!json.empty()) sink_(std::move(json));
  }
}

}  // namespace legd::web
