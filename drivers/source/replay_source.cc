#include "drivers/source/replay_source.h"

namespace legd::source {

void ReplaySource::Start() {
  thread_ = std::thread([this] { Run(); });
}

void ReplaySource::Stop() {
  {
    legd::MutexLock lock(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

bool ReplaySource::SleepUntil(MonoTime t) {
  legd::MutexLock lock(&mu_);
  mu_.AwaitUntil(absl::Condition(&stop_), t);
  return !stop_;
}

}  // namespace legd::source
