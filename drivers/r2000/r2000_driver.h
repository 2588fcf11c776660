#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/laser_scan.h"
#include "base/mutex.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/http_client.h"
#include "drivers/r2000/packet_check.h"
#include "drivers/r2000/pfsdp_client.h"
#include "drivers/r2000/r2000_options.h"
#include "drivers/r2000/scan_rate_meter.h"
#include "drivers/r2000/scan_stream.h"
#include "drivers/r2000/watchdog_feeder.h"
#include "drivers/session/session_loop.h"

namespace legd::r2000 {

// The live R2000 source. On its own thread it runs sessions: probe the
// protocol, identify the device, set frequency and samples, request a TCP or
// UDP handle (watchdog on), connect, start the output, feed the watchdog from
// a timer, and turn the byte stream into scans (framer → parser → assembler,
// sensor time mapped to host time, ScanStream). Only packets scanned with
// the settings it set and scans without an unusable status flag become
// scans (ScanAssembler). Over UDP the data socket is connected to the
// sensor's address, so the kernel drops anyone else's datagrams, and any
// that still arrive from elsewhere are counted and ignored. Any failure -
// the device rebooting, a pulled cable, an expired watchdog, a stalled
// stream, a device error - ends the session; the handle is stopped and
// released on every exit path, and a new session starts after an
// exponential back-off.
//
// Time: the data timeout (a stalled stream), the scan rate, the watchdog
// feeds and the decode time run on the injected clock's monotonic reading
// (the back-off between sessions, the socket poll and the HTTP and connect
// timeouts on the host's), and each scan is handed on with the reading taken as
// the read that completed it returned - or, when its bytes were already
// waiting while this thread ran the last scan's callback, the reading when
// the socket was last seen empty - so that whoever decides to move on it
// can age it from no later than its arrival. Sensor times are mapped onto the same
// clock's wall reading, for tracking and the API only.
class R2000Driver {
 public:
  enum class Phase { kStarting, kStreaming, kReconnecting, kStopped };
  struct State {
    Phase phase = Phase::kStarting;
    std::string device;  // vendor, product, serial and firmware, once known
    double scan_rate_hz = 0;
    uint64_t scans = 0;
    ScanStream::Counters stream;     // packets and scans, over all sessions
    uint64_t foreign_datagrams = 0;  // UDP from another address than the sensor's (ignored)
    uint64_t sessions = 0;           // sessions started (1 + reconnects)
    std::string last_mismatch;       // what differed in the latest mismatched packet
    std::string last_flagged;        // status flags of the latest flagged scan
    std::string warnings;            // device warnings of the latest scan (empty: none)
    std::string last_error;
  };
  // `arrival`: no later than the scan's last bytes arrived (see above). `decode_s`: wall time spent
  // framing, parsing and assembling the packets of this scan (the pipeline's decode stage).
  using ScanCallback = std::function<void(LaserScan scan, MonoTime arrival, double decode_s)>;
  // Called on every phase change and about once a second while streaming.
  using StateCallback = std::function<void(const State& state)>;

  // `clock` must outlive the driver.
  R2000Driver(R2000Options options, const Clock* clock, std::unique_ptr<HttpClientInterface> http,
              ScanCallback on_scan, StateCallback on_state);
  ~R2000Driver();  // Stop()
  R2000Driver(const R2000Driver&) = delete;
  R2000Driver& operator=(const R2000Driver&) = delete;

  void Start();
  // Returns within about 0.1 s plus the time to release the handle (at most
  // 0.5 s per cleanup request when the device does not answer).
  void Stop();
  State state() const;

 private:
  // The sensor's handle and the socket its scans come on.
  struct DataChannel {
    PfsdpClient::Handle handle;
    net::UniqueFd fd;
    std::optional<sockaddr_in> udp_peer;  // UDP: the sensor's address, whose datagrams alone count
  };
  struct StreamState;

  void Run();
  absl::Status Session();
  // Session's steps, in order.
  absl::Status Configure(PfsdpClient* client);
  absl::StatusOr<DataChannel> RequestHandle(PfsdpClient* client);
  absl::Status ConnectTcp(DataChannel* channel);  // TCP: the data connection; UDP: nothing
  // Reads scans from the data socket until the session ends. `requested`:
  // when the sensor was told to start sending.
  absl::Status Stream(const DataChannel& channel, const WatchdogFeeder& feeder, MonoTime requested);
  // Stream's steps, each turn of its loop: one read decoded into scans
  // (returns the clock as the read returned), the stall check, the state.
  absl::StatusOr<MonoTime> ReadAndDecode(const DataChannel& channel, StreamState* st);
  absl::Status CheckStall(MonoTime now, const StreamState& st) const;
  void ReportProgress(MonoTime now, StreamState* st);
  void Account(const State& before, const ScanStream& stream, uint64_t foreign);
  void CountScan(MonoTime arrival);
  bool stopping() const;
  void SetPhase(Phase phase, const std::string& error = "");
  void Publish();

  const R2000Options options_;
  const NegotiatedSettings settings_;
  const Clock* const clock_;
  // The sensor's clock is mapped onto the host's steady time shown as a
  // wall time (the wall clock at start plus monotonic time since), so a
  // step of the host's wall clock neither breaks tracking nor moves the
  // scans' stamps.
  const SteadyWallTime wall_;
  const std::unique_ptr<HttpClientInterface> http_;
  const ScanCallback on_scan_;
  const StateCallback on_state_;

  session::SessionLoop loop_;
  mutable legd::Mutex mu_;
  State state_ ABSL_GUARDED_BY(mu_);
  ScanRateMeter rate_ ABSL_GUARDED_BY(mu_);
  std::thread thread_;
};

const char* PhaseName(R2000Driver::Phase phase);

}  // namespace legd::r2000
