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
  return std::isfinite(s.linear_mps) && std::isfinite(s.angular_radps) &&
         std::isfinite(s.left_wheel_mps) && std::isfinite(s.right_wheel_mps);
}

}  // namespace

SetpointGuard::SetpointGuard(double timeout_scan_periods, std::vector<bool> watches_stop_zone)
    : periods_(timeout_scan_periods) {
  for (bool w : watches_stop_zone) {
    Feed f;
    f.watches_stop_zone = w;
    feeds_.push_back(f);
  }
  if (feeds_.empty()) feeds_.push_back(Feed{});
}

bool SetpointGuard::Offer(const VelocitySetpoint& s, MonoTime arrival,
                          absl::Duration nominal_period, uint64_t epoch, size_t sensor) {
  if (epoch != epoch_ || sensor >= feeds_.size()) return false;
  Feed& f = feeds_[sensor];
  const bool runs_back = f.latest_arrival && arrival < *f.latest_arrival;
  // From a scan older than that LiDAR's newest: a bug upstream. Refused, so
  // older data can never stand in for newer.
  if (runs_back && s.scan_sequence <= f.latest_sequence) return false;
  f.nominal = nominal_period > absl::ZeroDuration() ? nominal_period : absl::ZeroDuration();
  if (f.latest_arrival && !runs_back) {
    f.gaps.push_back(arrival - *f.latest_arrival);
    if (f.gaps.size() > kGaps) f.gaps.pop_front();
    // The median gap: two scans completing in one read (a zero gap) or one
    // dropped scan (a double gap) do not move it. Taken here, not at each
    // of the motion loop's 100 Hz questions.
    std::vector<absl::Duration> sorted(f.gaps.begin(), f.gaps.end());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    f.median_gap = sorted[sorted.size() / 2];
  }
  f.latest_arrival = arrival;
  f.latest_sequence = std::max(f.latest_sequence, s.scan_sequence);
  any_arrival_ = true;
  latest_ = s;
  latest_stale_at_ = StaleAtOfWatched();
  return true;
}

std::optional<MonoTime> SetpointGuard::StaleAtOfWatched() const {
  std::optional<MonoTime> at;
  for (size_t k = 0; k < feeds_.size(); ++k) {
    const Feed& f = feeds_[k];
    if (!f.watches_stop_zone) continue;
    // A LiDAR of the stop zone that never delivered: nothing is known there.
    if (!f.latest_arrival) return std::nullopt;
    const MonoTime stale = *f.latest_arrival + timeout(k);
    if (!at || stale < *at) at = stale;
  }
  return at;
}

std::optional<MonoTime> SetpointGuard::latest_arrival() const {
  std::optional<MonoTime> oldest;
  for (const Feed& f : feeds_) {
    if (!f.watches_stop_zone) continue;
    if (!f.latest_arrival) return std::nullopt;
    if (!oldest || *f.latest_arrival < *oldest) oldest = f.latest_arrival;
  }
  return oldest;
}

absl::Duration SetpointGuard::period(size_t sensor) const {
  const Feed& f = feeds_[std::min(sensor, feeds_.size() - 1)];
  const absl::Duration p =
      f.nominal > absl::ZeroDuration() ? f.nominal : f.median_gap.value_or(kUnknownPeriod);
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
  if (!latest_ || !latest_stale_at_) return std::nullopt;
  return latest_stale_at_;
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
    zero.limit_reason = any_arrival_ ? LimitReason::kStaleScan : LimitReason::kNoTarget;
  } else if (!latest_stale_at_ || !(now < *latest_stale_at_)) {
    zero.limit_reason = LimitReason::kStaleScan;
  } else if (!Finite(*latest_)) {
    zero.limit_reason = LimitReason::kInvalidSetpoint;
  } else {
    return *latest_;
  }
  return zero;
}

}  // namespace legd::following
