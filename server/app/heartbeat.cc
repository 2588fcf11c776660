#include "server/app/heartbeat.h"

namespace legd::app {

Heartbeat::Heartbeat(absl::Duration period, std::function<std::string()> make_line,
                     std::ostream* out, const Clock* clock)
    : period_(period),
      clock_(clock),
      start_(clock->Monotonic()),
      make_line_(std::move(make_line)),
      out_(out) {
  thread_ = std::thread([this] { Run(); });
}

Heartbeat::~Heartbeat() { Stop(); }

void Heartbeat::Stop() {
  {
    legd::MutexLock lock(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

void Heartbeat::Run() {
  // On the monotonic clock: a step of the wall clock neither bunches the
  // lines nor stops them.
  MonoTime next = start_ + period_;
  while (true) {
    {
      legd::MutexLock lock(&mu_);
      // Await with a deadline wakes as soon as stop_ is set.
      if (mu_.AwaitUntil(absl::Condition(&stop_), next, *clock_)) return;
    }
    // Fixed-rate, not fixed-delay, so the lines do not drift; the schedule
    // is decided as the line falls due, before it is made.
    const MonoTime now = clock_->Monotonic();
    next += period_;
    if (next < now) next = now + period_;
    *out_ << make_line_() << std::endl;
  }
}

}  // namespace legd::app
