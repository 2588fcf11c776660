#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/time/time.h"
#include "absl/types/span.h"
#include "base/laser_scan.h"
#include "drivers/hokuyo/scan_command.h"
#include "drivers/hokuyo/scip_framer.h"
#include "drivers/hokuyo/scip_reply.h"
#include "drivers/hokuyo/timestamp_unwrapper.h"
#include "drivers/r2000/sensor_clock.h"

namespace legd::hokuyo {

// One streaming session's bytes to scans: framing, reply parsing, the
// checks of §C10 step 4 (echo prefix, status 99, every sum, the value
// count), the 24-bit clock unwrapped and mapped onto host time. Pure: the
// caller reads the socket and says when each read returned, so the live
// driver stays a thin loop around it and a fuzzer can drive it.
class HokuyoStream {
 public:
  // Monotonic over the session; the driver adds them to earlier sessions'.
  struct Counters {
    uint64_t replies = 0;        // blocks framed
    uint64_t scans = 0;          // published
    uint64_t bad_replies = 0;    // ours but unusable: a bad sum, a cut block, a wrong length
    uint64_t junk_blocks = 0;    // unparseable and not ours (garbage that ends in an empty line)
    uint64_t error_status = 0;   // our echo with a status other than 99 (and 0M)
    uint64_t unstable = 0;       // status 0M: skipped, as hokuyolx does (◐)
    uint64_t other_replies = 0;  // not ours: acks, late replies to earlier commands
    uint64_t resyncs = 0;        // garbage cut out of the stream
    uint64_t skipped_bytes = 0;
    uint64_t timestamp_gaps = 0;  // a scan missing by the sensor's clock
    uint64_t clock_resets = 0;    // the sensor's clock went back (RS, reboot)

    Counters operator+(const Counters& o) const;
    // What counts against the driver's error budget (§C10 step 5).
    uint64_t errors() const { return bad_replies + error_status; }
  };
  using OnScan = std::function<void(LaserScan scan)>;

  // `above_dmax_is_free`: as in ToLaserScan.
  HokuyoStream(SensorParameters params, ScanCommand command, bool above_dmax_is_free = false);

  // The bytes one read returned at `wall` (the host's wall clock). Calls
  // `on_scan` for each scan they complete, in order, with acquisition_time
  // on the host's wall clock.
  void Add(absl::Span<const uint8_t> bytes, absl::Time wall, const OnScan& on_scan);

  Counters counters() const;
  // Why the latest reply was refused (empty: none was).
  const std::string& last_error() const { return last_error_; }
  // The raw timestamp of the latest scan, for diagnostics.
  std::optional<uint32_t> last_timestamp_ms() const { return last_ts_; }

 private:
  bool LooksOurs(const std::string& block) const;
  void OnBlock(const std::string& block, absl::Time wall, const OnScan& on_scan);
  void OnScanReply(const ScipReply& reply, absl::Time wall, const OnScan& on_scan);
  bool Ours(ScipReply* reply);

  const SensorParameters params_;
  const ScanCommand command_;
  const std::string prefix_;
  const bool above_dmax_is_free_;
  ScipFramer framer_;
  TimestampUnwrapper unwrapper_;
  r2000::SensorClock clock_;
  Counters counters_;
  std::string block_;
  std::string last_error_;
  std::optional<uint32_t> last_ts_;
  std::optional<int64_t> last_unwrapped_;
};

}  // namespace legd::hokuyo
