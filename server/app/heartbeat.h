#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <thread>

#include "absl/time/time.h"
#include "base/mutex.h"

namespace legd {

// Prints one status line per period on its own thread until stopped. The line
// comes from `make_line`, called on that thread. Stop() returns at once, not
// after the rest of the period.
class Heartbeat {
 public:
  Heartbeat(absl::Duration period, std::function<std::string()> make_line, std::ostream* out);
  ~Heartbeat();
  void Stop();

 private:
  void Run();

  const absl::Duration period_;
  const std::function<std::string()> make_line_;
  std::ostream* const out_;
  legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd
