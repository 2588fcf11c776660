#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "absl/time/time.h"
#include "base/clock.h"
#include "server/following/following_controller.h"

namespace legd::following {

// What the motor loop sends, decided at its own rate on the host's
// monotonic clock: the controller's latest setpoint while the scan it came
// from arrived less than `timeout_scan_periods` (< 2) scan periods ago, and
// zero - with the reason - otherwise (stale scans), on e-stop, on a driver
// fault, after shutdown and for a setpoint with a non-finite number in it. Nothing the sensor says enters the decision:
// the age runs from the scan's arrival on this host, and the period is the
// one the source configured its sensor for, or, where it configured none
// (recordings, fed scans), the median gap between recent arrivals (0.1 s
// until two scans have come); never longer than 0.2 s, whatever either says.
//
// A setpoint computed before an e-stop or a fault was set or cleared is
// never sent after it: each change starts a new epoch, and an offer
// computed in an older epoch is refused. Pure: the loop passes the time.
class SetpointGuard {
 public:
  explicit SetpointGuard(double timeout_scan_periods) : periods_(timeout_scan_periods) {}

  // The epoch to pass back with a setpoint that is about to be computed.
  uint64_t epoch() const { return epoch_; }
  // `s` computed from a scan that arrived at `arrival`, in `epoch`.
  // `nominal_period`: the source's configured scan period, zero if none.
  // Returns false (and keeps nothing) when the epoch has passed or the
  // scan arrived before the newest one offered.
  bool Offer(const VelocitySetpoint& s, MonoTime arrival, absl::Duration nominal_period, uint64_t epoch);

  absl::Duration period() const;
  absl::Duration timeout() const { return period() * periods_; }
  void SetEmergencyStop(bool on);
  void SetDriverFault(bool on);
  void Shutdown() { shutdown_ = true; }
  bool emergency_stop() const { return estop_; }
  bool driver_fault() const { return fault_; }
  // When the latest scan arrived (none yet: nullopt).
  std::optional<MonoTime> latest_arrival() const { return latest_arrival_; }

  // `wall_now` only stamps a zero for the API.
  VelocitySetpoint Command(MonoTime now, absl::Time wall_now) const;
  // When the latest setpoint goes stale (none: nullopt), so the motor loop
  // can send the zero at that instant rather than up to a tick later.
  std::optional<MonoTime> stale_at() const;

 private:
  void NewEpoch();

  const double periods_;
  absl::Duration nominal_ = absl::ZeroDuration();
  std::deque<absl::Duration> gaps_;  // between recent arrivals, newest last
  std::optional<absl::Duration> median_gap_;
  std::optional<VelocitySetpoint> latest_;
  std::optional<MonoTime> latest_arrival_;
  uint64_t epoch_ = 0;
  bool estop_ = false, fault_ = false, shutdown_ = false;
};

}  // namespace legd::following
