#include "server/following/setpoint_guard.h"

#include <algorithm>

namespace legd::following {

void SetpointGuard::Offer(const VelocitySetpoint& s) {
  if (latest_ && s.time > latest_->time) {
    const absl::Duration gap = s.time - latest_->time;
    // The smallest recent gap: a dropped scan must not stretch the timeout.
    period_ = gaps_ == 0 ? gap : std::min(period_ * 1.02, gap);
    ++gaps_;
  }
  latest_ = s;
}

VelocitySetpoint SetpointGuard::Command(absl::Time now) const {
  VelocitySetpoint zero;
  zero.time = now;
  if (latest_) {
    zero.scan_sequence = latest_->scan_sequence;
    zero.scan_acquisition_time = latest_->scan_acquisition_time;
  }
  if (shutdown_) {
    zero.limit_reason = LimitReason::kShutdown;
  } else if (estop_) {
    zero.limit_reason = LimitReason::kEmergencyStop;
  } else if (fault_) {
    zero.limit_reason = LimitReason::kDriverFault;
  } else if (!latest_ || now - latest_->time > timeout()) {
    zero.limit_reason = latest_ ? LimitReason::kStaleScan : LimitReason::kNoTarget;
  } else {
    return *latest_;
  }
  return zero;
}

}  // namespace legd::following
