#include "server/following/setpoint_guard.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace legd::following {
namespace {

constexpr absl::Duration kUnknownPeriod = absl::Milliseconds(100);
// The longest period the age limit is ever made of: 5 Hz, slower than any
// LiDAR legd drives from. A source whose scans come further apart (a 1 Hz
// feeder, a stalling bridge, a slow replay) moves the wheels in bursts at
// worst, never on data older than timeout_scan_periods x 0.2 s.
constexpr absl::Duration kLongestPeriod = absl::Milliseconds(200);
constexpr size_t kGaps = 9;  // odd: the median is one of them

// Every number that goes to the wheels: a NaN would reach a motor driver's
// integer conversion, where it is undefined.
bool Finite(const VelocitySetpoint& s) {
  return std::isfinite(s.linear_mps) && std::isfinite(s.angular_radps) && std::isfinite(s.left_wheel_mps) &&
         std::isfinite(s.right_wheel_mps);
}

}  // namespace

bool SetpointGuard::Offer(const VelocitySetpoint& s, MonoTime arrival, absl::Duration nominal_period,
                          uint64_t epoch) {
  if (epoch != epoch_) return false;
  // From a scan older than the newest one: a bug upstream. Refused, so
  // older data can never stand in for newer.
  if (latest_arrival_ && arrival < *latest_arrival_) return false;
  nominal_ = nominal_period > absl::ZeroDuration() ? nominal_period : absl::ZeroDuration();
  if (latest_arrival_) {
    gaps_.push_back(arrival - *latest_arrival_);
    if (gaps_.size() > kGaps) gaps_.pop_front();
    // The median gap: two scans completing in one read (a zero gap) or one
    // dropped scan (a double gap) do not move it. Taken here, not at each
    // of the motion loop's 100 Hz questions.
    std::vector<absl::Duration> sorted(gaps_.begin(), gaps_.end());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    median_gap_ = sorted[sorted.size() / 2];
  }
  latest_arrival_ = arrival;
  latest_ = s;
  return true;
}

absl::Duration SetpointGuard::period() const {
  const absl::Duration p = nominal_ > absl::ZeroDuration() ? nominal_ : median_gap_.value_or(kUnknownPeriod);
  return std::min(p, kLongestPeriod);
}

void SetpointGuard::NewEpoch() {
  ++epoch_;
  // The held setpoint was computed before the change: after an e-stop or
  // a fault clears, motion waits for a setpoint computed after it.
  latest_.reset();
}

void SetpointGuard::SetEmergencyStop(bool on) {
  if (on == estop_) return;
  estop_ = on;
  NewEpoch();
}

void SetpointGuard::SetDriverFault(bool on) {
  if (on == fault_) return;
  fault_ = on;
  NewEpoch();
}

std::optional<MonoTime> SetpointGuard::stale_at() const {
  if (!latest_ || !latest_arrival_) return std::nullopt;
  return *latest_arrival_ + timeout();
}

VelocitySetpoint SetpointGuard::Command(MonoTime now, absl::Time wall_now) const {
  VelocitySetpoint zero;
  zero.time = wall_now;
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
  } else if (!latest_) {
    zero.limit_reason = latest_arrival_ ? LimitReason::kStaleScan : LimitReason::kNoTarget;
  } else if (!(now < *stale_at())) {
    zero.limit_reason = LimitReason::kStaleScan;
  } else if (!Finite(*latest_)) {
    zero.limit_reason = LimitReason::kInvalidSetpoint;
  } else {
    return *latest_;
  }
  return zero;
}

}  // namespace legd::following
