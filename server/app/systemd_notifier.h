#pragma once

#include <optional>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace legd::app {

// legd's side of systemd's service protocol (sd_notify(3), through
// libsystemd): READY=1 once it serves, STOPPING=1 when it shuts down, a
// STATUS= line, and WATCHDOG=1 keep-alives for `WatchdogSec=`. Outside
// systemd ($NOTIFY_SOCKET unset) every message is dropped and OK, so the
// same binary runs under any supervisor. Calls may come from any thread.
class SystemdNotifier {
 public:
  // The shortest watchdog timeout legd takes (FromEnvironment refuses less).
  static constexpr absl::Duration kMinWatchdogTimeout = absl::Milliseconds(200);

  // Reads the environment systemd set: the watchdog's timeout from
  // $WATCHDOG_USEC when $WATCHDOG_PID (if set) is this process. A value
  // systemd would never set is INVALID_ARGUMENT naming it: a watchdog the
  // daemon cannot feed would kill it, as would one below
  // kMinWatchdogTimeout.
  static absl::StatusOr<SystemdNotifier> FromEnvironment();

  // Whether a service manager listens ($NOTIFY_SOCKET is set).
  bool active() const { return active_; }
  // The watchdog's timeout, when systemd runs one for this process.
  std::optional<absl::Duration> watchdog_timeout() const { return watchdog_timeout_; }

  absl::Status Ready(std::string_view status) const;
  absl::Status Stopping() const;
  absl::Status Status(std::string_view status) const;
  absl::Status Watchdog() const;

 private:
  SystemdNotifier(bool active, std::optional<absl::Duration> watchdog_timeout)
      : active_(active), watchdog_timeout_(watchdog_timeout) {}
  // One datagram of newline-separated assignments.
  absl::Status Send(std::string_view message) const;

  bool active_;
  std::optional<absl::Duration> watchdog_timeout_;
};

}  // namespace legd::app
