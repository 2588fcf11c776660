#include "base/realtime_priority.h"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace legd {

absl::Status RaiseThreadToRealtime(int priority) {
  if (!(priority >= 1 && priority <= 99)) {
    return absl::InvalidArgumentError(
        absl::StrCat("real-time priority ", priority, " is outside 1..99"));
  }
  sched_param p{};
  p.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); rc != 0) {
    const std::string why = absl::StrCat("SCHED_FIFO ", priority, ": ", std::strerror(rc));
    return rc == EPERM ? absl::PermissionDeniedError(why) : absl::InternalError(why);
  }
  return absl::OkStatus();
}

}  // namespace legd
