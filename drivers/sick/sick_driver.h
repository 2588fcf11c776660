#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/laser_scan.h"
#include "base/mutex.h"
#include "drivers/r2000/scan_rate_meter.h"
#include "drivers/session/session_loop.h"
#include "drivers/sick/cola_telegram.h"
#include "drivers/sick/sick_options.h"
#include "drivers/sick/sick_scan_stream.h"

namespace legd::sick {

// The live SICK CoLa source (TiM5xx/TiM7xx, LMS1xx/LMS5xx over TCP). On its
// own thread it runs sessions: connect, log in (optional), identify
// (DeviceIdent), check SCdevicestate, start the measurement (with a login),
// register for LMDscandata, and turn the byte stream into scans
// (SickScanStream: framer, decoder, device status, device clock). One
// request is in flight at a time, and scans that arrive while it waits are
// published all the same (answers and scans interleave). Scans whose
// device status is an error are dropped. Any failure - a refused login, an
// sFA, an unanswered request (also how a wrong dialect shows), the device
// closing or rebooting, no scan for data_timeout - ends the session, and a
// new one starts after an exponential back-off.
//
// Time: every timeout and the scan rate run on the injected clock's
// monotonic reading, and each scan is handed on with the reading taken as
// the read that completed it returned. The device's clock is mapped onto
// the same clock's steady wall time (acquisition_time), for tracking and
// the API only.
class SickDriver {
 public:
  enum class Phase { kStarting, kStreaming, kReconnecting, kStopped };
  struct State {
    Phase phase = Phase::kStarting;
    std::string device;  // "LMS5xx V1.80 serial ...", once known
    double scan_rate_hz = 0;
    uint64_t scans = 0;
    SickScanStream::Counters stream;  // over all sessions
    uint64_t sessions = 0;            // started (1 + reconnects)
    uint64_t other_telegrams = 0;     // neither a scan nor a pending answer
    std::string device_status;        // of the latest dropped or warned scan ("00 01")
    std::string last_error;
  };
  using ScanCallback = std::function<void(LaserScan scan, MonoTime arrival)>;
  // Called on every phase change and about once a second while streaming.
  using StateCallback = std::function<void(const State& state)>;

  // `clock` must outlive the driver.
  SickDriver(SickOptions options, const Clock* clock, ScanCallback on_scan, StateCallback on_state);
  ~SickDriver();  // Stop()
  SickDriver(const SickDriver&) = delete;
  SickDriver& operator=(const SickDriver&) = delete;

  // INVALID_ARGUMENT (and no thread) for options that fail
  // ValidateSickOptions.
  absl::Status Start();
  // Returns within about 0.1 s (the poll period), or connect_timeout while
  // a connection is being made.
  void Stop();
  State state() const;

 private:
  struct Session;
  void Run();
  absl::Status RunSession();
  absl::Status Handshake(Session* s);
  // Sends one request and reads until its answer, publishing scans.
  absl::StatusOr<Telegram> Exchange(Session* s, const std::string& payload, absl::string_view type,
                                    absl::string_view name);
  absl::StatusOr<uint8_t> ExchangeByte(Session* s, const std::string& payload,
                                       absl::string_view type, absl::string_view name);
  absl::Status Stream(Session* s);
  // One wait of at most the poll period and at most one read.
  absl::Status Pump(Session* s, const SickScanStream::OnTelegram& on_other);
  void Account(const Session& s);
  bool stopping() const;
  void SetPhase(Phase phase, const std::string& error = "");
  void Publish();

  const SickOptions options_;
  const Clock* const clock_;
  const SteadyWallTime wall_;
  const ScanCallback on_scan_;
  const StateCallback on_state_;

  session::SessionLoop loop_;
  mutable legd::Mutex mu_;
  State state_ ABSL_GUARDED_BY(mu_);
  r2000::ScanRateMeter rate_ ABSL_GUARDED_BY(mu_);
  std::thread thread_;
};

const char* PhaseName(SickDriver::Phase phase);

}  // namespace legd::sick
