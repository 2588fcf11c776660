#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "absl/time/time.h"
#include "base/clock.h"
#include "server/following/following_controller.h"

namespace legd::following {

// What the motor loop sends, decided at its own rate on the host's
// monotonic clock: the controller's latest setpoint while the scan it came
// from arrived less than `timeout_scan_periods` (< 2) scan periods ago, and
// zero - with the reason - otherwise (stale scans), on e-stop, on a driver
// fault, after shutdown and for a setpoint with a non-finite number in it. Nothing the sensor says
// enters the decision: the age runs from the scan's arrival on this host, and the period is the one
// the source configured its sensor for, or, where it configured none (recordings, fed scans), the
// median gap between recent arrivals (0.1 s until two scans have come); never longer than 0.2 s,
// whatever either says.
//
// On a robot with several LiDARs the rule holds per LiDAR that watches the
// stop zone: a setpoint goes stale when the oldest of their latest scans
// does (each aged by its own period), and no setpoint moves the wheels
// before every one of them has delivered. The other LiDARs only feed
// tracking.
//
// A setpoint computed before an e-stop or a fault was set or cleared is
// never sent after it: each change starts a new epoch, and an offer
// computed in an older epoch is refused. Pure: the loop passes the time.
class SetpointGuard {
 public:
  // `watches_stop_zone[k]`: whether LiDAR k does (one entry per LiDAR; at
  // least one true).
  explicit SetpointGuard(double timeout_scan_periods, std::vector<bool> watches_stop_zone = {true});

  // The epoch to pass back with a setpoint that is about to be computed.
  uint64_t epoch() const { return epoch_; }
  // `s` computed from a scan of LiDAR `sensor` that arrived at `arrival`
  // (and the latest scans of the others), in `epoch`. `nominal_period`: the
  // source's configured scan period, zero if none. Returns false (and keeps
  // nothing) when the epoch has passed or when a scan no newer than that
  // LiDAR's newest one offered (by `s.scan_sequence`) arrived before it. A
  // newer scan dated before it (each read's date is a bound of its own, and
  // one may be a wake's latency late where the next is exact) is taken,
  // aged from its own, earlier date.
  bool Offer(const VelocitySetpoint& s, MonoTime arrival, absl::Duration nominal_period,
             uint64_t epoch, size_t sensor = 0);

  // LiDAR `sensor`'s scan period, and the age at which its data is stale.
  absl::Duration period(size_t sensor = 0) const;
  absl::Duration timeout(size_t sensor = 0) const { return period(sensor) * periods_; }
  void SetEmergencyStop(bool on);
  void SetDriverFault(bool on);
  void Shutdown() { shutdown_ = true; }
  bool emergency_stop() const { return estop_; }
  bool driver_fault() const { return fault_; }
  // When the latest scan arrived: of the LiDAR watching the stop zone whose
  // latest scan is oldest (nullopt while one of them has delivered none).
  std::optional<MonoTime> latest_arrival() const;
  // Whether any LiDAR has delivered a scan.
  bool any_arrival() const { return any_arrival_; }

  // `wall_now` only stamps a zero for the API.
  VelocitySetpoint Command(MonoTime now, absl::Time wall_now) const;
  // When the latest setpoint goes stale (none: nullopt), so the motor loop
  // can send the zero at that instant rather than up to a tick later.
  std::optional<MonoTime> stale_at() const;

 private:
  void NewEpoch();

  // One LiDAR's arrivals.
  struct Feed {
    bool watches_stop_zone = true;
    absl::Duration nominal = absl::ZeroDuration();
    std::deque<absl::Duration> gaps;  // between recent arrivals, newest last
    std::optional<absl::Duration> median_gap;
    std::optional<MonoTime> latest_arrival;
    uint64_t latest_sequence = 0;
  };
  // When a setpoint offered now goes stale: the earliest of the watching
  // LiDARs' latest arrivals plus their timeouts (nullopt: one has none yet).
  std::optional<MonoTime> StaleAtOfWatched() const;

  const double periods_;
  std::vector<Feed> feeds_;
  std::optional<VelocitySetpoint> latest_;
  std::optional<MonoTime> latest_stale_at_;  // of latest_; nullopt: stale from the start
  bool any_arrival_ = false;
  uint64_t epoch_ = 0;
  bool estop_ = false, fault_ = false, shutdown_ = false;
};

}  // namespace legd::following
