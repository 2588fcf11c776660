#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "server/common/mutex.h"
#include "absl/time/time.h"
#include "drivers/r2000/http_client.h"
#include "drivers/r2000/r2000_options.h"
#include "server/perception/laser_scan.h"

namespace legd::r2000 {

// The live R2000 source. On its own thread it runs sessions: probe the
// protocol, identify the device, set frequency and samples, request a TCP or
// UDP handle (watchdog on), connect, start the output, feed the watchdog from
// a timer, and turn the byte stream into scans (framer → parser → assembler,
// sensor time mapped to host time). Any failure - the device rebooting, a
// pulled cable, an expired watchdog, a stalled stream, a device error - ends
// the session; the handle is stopped and released on every exit path, and a
// new session starts after an exponential back-off.
class R2000Driver {
 public:
  enum class Phase { kStarting, kStreaming, kReconnecting, kStopped };
  struct State {
    Phase phase = Phase::kStarting;
    std::string device;  // vendor, product, serial and firmware, once known
    double scan_rate_hz = 0;
    uint64_t scans = 0;
    uint64_t packets = 0;
    uint64_t lost_packets = 0;
    uint64_t incomplete_scans = 0;
    uint64_t invalid_packets = 0;  // framed but not parseable
    uint64_t resyncs = 0;          // framer searches after garbage or a torn packet
    uint64_t sessions = 0;         // sessions started (1 + reconnects)
    std::string last_error;
  };
  // `decode_s`: wall time spent framing, parsing and assembling the
  // packets of this scan (the pipeline's decode stage).
  using ScanCallback = std::function<void(perception::LaserScan scan, double decode_s)>;
  // Called on every phase change and about once a second while streaming.
  using StateCallback = std::function<void(const State& state)>;

  R2000Driver(R2000Options options, std::unique_ptr<HttpClientInterface> http, ScanCallback on_scan,
              StateCallback on_state);
  ~R2000Driver();  // Stop()
  R2000Driver(const R2000Driver&) = delete;
  R2000Driver& operator=(const R2000Driver&) = delete;

  void Start();
  // Returns within about 0.1 s plus the time to release the handle (at most
  // 0.5 s per cleanup request when the device does not answer).
  void Stop();
  State state() const;

 private:
  void Run();
  absl::Status Session();
  bool stopping() const;
  void SetPhase(Phase phase, const std::string& error = "");
  void Publish();

  const R2000Options options_;
  const std::unique_ptr<HttpClientInterface> http_;
  const ScanCallback on_scan_;
  const StateCallback on_state_;

  mutable legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  State state_ ABSL_GUARDED_BY(mu_);
  std::deque<absl::Time> recent_scans_ ABSL_GUARDED_BY(mu_);
  std::thread thread_;
};

const char* PhaseName(R2000Driver::Phase phase);

}  // namespace legd::r2000
