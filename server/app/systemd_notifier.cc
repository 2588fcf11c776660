#include "server/app/systemd_notifier.h"

#include <systemd/sd-daemon.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "absl/strings/str_cat.h"

namespace legd::app {
namespace {

// STATUS= is one line: a newline would start another assignment.
std::string OneLine(std::string_view text) {
  std::string line(text);
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return line;
}

}  // namespace

absl::StatusOr<SystemdNotifier> SystemdNotifier::FromEnvironment() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  const bool active = socket != nullptr && socket[0] != '\0';
  uint64_t usec = 0;
  // 0: no watchdog, or one for another process (WATCHDOG_PID).
  const int enabled = sd_watchdog_enabled(/*unset_environment=*/0, &usec);
  if (enabled < 0) {
    const char* value = std::getenv("WATCHDOG_USEC");
    const char* pid = std::getenv("WATCHDOG_PID");
    return absl::InvalidArgumentError(absl::StrCat(
        "systemd watchdog: WATCHDOG_USEC=", value ? value : "", " WATCHDOG_PID=", pid ? pid : "",
        " is not a timeout for this process: ", std::strerror(-enabled)));
  }
  std::optional<absl::Duration> timeout;
  if (enabled > 0) timeout = absl::Microseconds(static_cast<int64_t>(usec));
  // Keep-alives go out while the motion loop (10 ms a turn, plus a motor
  // write) turned within half the timeout: below this, a healthy daemon
  // would be killed again and again.
  if (timeout && *timeout < kMinWatchdogTimeout) {
    return absl::InvalidArgumentError(absl::StrCat(
        "systemd watchdog: WATCHDOG_USEC=", usec, " (WatchdogSec=", absl::FormatDuration(*timeout),
        ") is below ", absl::FormatDuration(kMinWatchdogTimeout),
        ": set WatchdogSec= to 1s or more"));
  }
  return SystemdNotifier(active, timeout);
}

absl::Status SystemdNotifier::Ready(std::string_view status) const {
  return Send(absl::StrCat("READY=1\nSTATUS=", OneLine(status)));
}

absl::Status SystemdNotifier::Stopping() const { return Send("STOPPING=1\nSTATUS=stopping"); }

absl::Status SystemdNotifier::Status(std::string_view status) const {
  return Send(absl::StrCat("STATUS=", OneLine(status)));
}

absl::Status SystemdNotifier::Watchdog() const { return Send("WATCHDOG=1"); }

absl::Status SystemdNotifier::Send(std::string_view message) const {
  if (!active_) return absl::OkStatus();
  const std::string text(message);
  const int r = sd_notify(/*unset_environment=*/0, text.c_str());
  if (r < 0) {
    return absl::UnavailableError(absl::StrCat("sd_notify to $NOTIFY_SOCKET: ", std::strerror(-r)));
  }
  return absl::OkStatus();
}

}  // namespace legd::app
