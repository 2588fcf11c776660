#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/clock.h"
#include "base/laser_scan.h"
#include "base/mutex.h"
#include "drivers/hokuyo/hokuyo_options.h"
#include "drivers/hokuyo/hokuyo_stream.h"
#include "drivers/hokuyo/scip_reply.h"
#include "drivers/r2000/scan_rate_meter.h"
#include "drivers/session/session_loop.h"

namespace legd::hokuyo {

class ScipLink;

// The live Hokuyo source (UST-10LX/20LX, UTM-30LX-EW; SCIP 2.0 over TCP).
// On its own thread it runs sessions (device-protocols.md §C10): connect,
// QT and drain whatever a previous client left streaming (TM2 first if the
// sensor is in time-adjust mode), optionally RS, then VV, PP and II, then
// MD or ME for an endless stream, and turn the byte stream into scans
// (HokuyoStream). A session ends - the connection is closed, and a new one
// starts after an exponential back-off - when the sensor closes or
// reboots, when no complete scan comes for `data_timeout`, or when more
// than `error_limit` scan replies are refused (bad sums, error statuses)
// with less than `error_window` between them, as Hokuyo's and ROS's
// drivers do.
//
// Time: every timeout runs on the injected clock's monotonic reading, and
// each scan is handed on with its arrival on it (see ScanCallback), so
// that whoever decides to move on it can age it from no later than that. The sensor's millisecond
// clock is unwrapped and mapped onto the same clock's steady wall time (acquisition_time), for
// tracking and the API only.
class HokuyoDriver {
 public:
  enum class Phase { kStarting, kStreaming, kReconnecting, kStopped };
  struct State {
    Phase phase = Phase::kStarting;
    std::string device;           // VV, once known
    std::string sensor_status;    // II STAT (texts differ by model ✘; shown, not judged)
    SensorParameters parameters;  // PP, once known
    double scan_rate_hz = 0;
    uint64_t scans = 0;
    HokuyoStream::Counters stream;  // over all sessions
    uint64_t stale_replies = 0;     // replies skipped while waiting for a command's (§C11.4)
    uint64_t sessions = 0;          // sessions started (1 + reconnects)
    std::string last_reply_error;   // why the latest refused reply was refused
    std::string last_error;         // why the latest session ended
  };
  // `arrival`: no later than the scan's last bytes arrived: the monotonic
  // reading as the read that completed it returned, or, for bytes that
  // waited while the last callback ran, as the socket was last seen empty
  // (ScipLink::ReadSome).
  using ScanCallback = std::function<void(LaserScan scan, MonoTime arrival)>;
  // Called on every phase change and about once a second while streaming.
  using StateCallback = std::function<void(const State& state)>;

  // INVALID_ARGUMENT for options out of range (ValidateHokuyoOptions).
  // `clock` must outlive the driver.
  static absl::StatusOr<std::unique_ptr<HokuyoDriver>> Create(HokuyoOptions options,
                                                              const Clock* clock,
                                                              ScanCallback on_scan,
                                                              StateCallback on_state);
  ~HokuyoDriver();  // Stop()
  HokuyoDriver(const HokuyoDriver&) = delete;
  HokuyoDriver& operator=(const HokuyoDriver&) = delete;

  void Start();
  // Returns within about 0.1 s.
  void Stop();
  State state() const;

 private:
  HokuyoDriver(HokuyoOptions options, const Clock* clock, ScanCallback on_scan,
               StateCallback on_state);
  void Run();
  absl::Status Session();
  // QT (and TM2), RS, VV, PP, II: the sensor idle and known.
  absl::Status Handshake(ScipLink* link, SensorParameters* params);
  absl::StatusOr<ScanCommand> MakeCommand(const SensorParameters& params) const;
  absl::Status Stream(ScipLink* link, const SensorParameters& params, const ScanCommand& command);
  void Account(const State& before, const HokuyoStream& stream);
  void CountScan(MonoTime arrival);
  bool stopping() const;
  void SetPhase(Phase phase, const std::string& error = "");
  void Publish();

  const HokuyoOptions options_;
  const Clock* const clock_;
  // Sensor time maps onto the host's steady time shown as a wall time, so
  // a step of the host's wall clock does not move the scans' stamps.
  const SteadyWallTime wall_;
  const ScanCallback on_scan_;
  const StateCallback on_state_;

  mutable legd::Mutex mu_;
  State state_ ABSL_GUARDED_BY(mu_);  // but sessions, which loop_ counts
  r2000::ScanRateMeter rate_ ABSL_GUARDED_BY(mu_);
  session::SessionLoop loop_;
  std::thread thread_;
};

const char* PhaseName(HokuyoDriver::Phase phase);

}  // namespace legd::hokuyo
