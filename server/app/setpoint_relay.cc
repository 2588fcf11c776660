#include "server/app/setpoint_relay.h"

namespace legd {

SetpointRelay::SetpointRelay(following::FollowingListener* listener, size_t capacity)
    : listener_(listener), capacity_(capacity < 1 ? 1 : capacity) {
  thread_ = std::thread([this] { Run(); });
}

SetpointRelay::~SetpointRelay() { Stop(); }

void SetpointRelay::Push(const following::VelocitySetpoint& sent) {
  legd::MutexLock l(&mu_);
  if (stop_) return;
  if (queue_.size() >= capacity_) {
    queue_.pop_front();
    ++dropped_;
  }
  queue_.push_back(sent);
}

void SetpointRelay::Stop() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

uint64_t SetpointRelay::dropped() const {
  legd::MutexLock l(&mu_);
  return dropped_;
}

void SetpointRelay::Run() {
  while (true) {
    following::VelocitySetpoint next;
    {
      legd::MutexLock l(&mu_);
      mu_.Await(absl::Condition(this, &SetpointRelay::Wakes));
      // Drain before stopping: the shutdown's zero is the last one queued.
      if (queue_.empty()) return;
      next = queue_.front();
      queue_.pop_front();
    }
    listener_->OnSetpoint(next);
  }
}

}  // namespace legd
