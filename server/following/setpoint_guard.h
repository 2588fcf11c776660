#pragma once

#include <optional>

#include "absl/time/time.h"
#include "server/following/following_controller.h"

namespace legd::following {

// What the motor loop sends, decided at its own rate: the controller's
// latest setpoint while it is fresh, and zero - with the reason - once it is
// older than `timeout_scan_periods` scan periods (stale scans), on e-stop,
// on a driver fault and after shutdown. The scan period is the smallest gap
// between recent setpoints (0.1 s until two have come). Pure: the loop
// passes its clock's time.
class SetpointGuard {
 public:
  explicit SetpointGuard(double timeout_scan_periods) : periods_(timeout_scan_periods) {}

  void Offer(const VelocitySetpoint& s);
  absl::Duration timeout() const { return period_ * periods_; }
  void SetEmergencyStop(bool on) { estop_ = on; }
  void SetDriverFault(bool on) { fault_ = on; }
  void Shutdown() { shutdown_ = true; }
  bool emergency_stop() const { return estop_; }
  // When the latest setpoint's scan completed (none yet: nullopt).
  std::optional<absl::Time> latest_time() const {
    return latest_ ? std::optional<absl::Time>(latest_->time) : std::nullopt;
  }

  VelocitySetpoint Command(absl::Time now) const;
  // When the latest setpoint goes stale (none yet: nullopt), so the motor
  // loop can send the zero at that instant rather than up to a tick later.
  std::optional<absl::Time> stale_at() const {
    return latest_ ? std::optional<absl::Time>(latest_->time + timeout()) : std::nullopt;
  }

 private:
  const double periods_;
  absl::Duration period_ = absl::Milliseconds(100);
  int gaps_ = 0;
  std::optional<VelocitySetpoint> latest_;
  bool estop_ = false, fault_ = false, shutdown_ = false;
};

}  // namespace legd::following
