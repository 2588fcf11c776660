#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "absl/types/span.h"
#include "base/laser_scan.h"
#include "drivers/r2000/packet_check.h"
#include "drivers/r2000/scan_assembler.h"
#include "drivers/r2000/sensor_clock.h"
#include "drivers/r2000/stream_framer.h"

namespace legd::r2000 {

// One session's scan data from the bytes of each read to scans: framing (a
// TCP stream, or a UDP datagram per read), parsing, assembly under the
// negotiated settings, and the sensor's clock mapped onto the host's wall
// clock. Pure: the caller does the reading and says when each read
// returned, so the live driver stays a thin loop around it.
class ScanStream {
 public:
  // Monotonic over the session; the driver adds them to earlier sessions'.
  struct Counters {
    uint64_t packets = 0;             // framed
    uint64_t invalid_packets = 0;     // framed but not parseable
    uint64_t mismatched_packets = 0;  // scanned with other settings (dropped)
    uint64_t lost_packets = 0;        // never seen (estimated)
    uint64_t incomplete_scans = 0;
    uint64_t flagged_scans = 0;  // dropped for an unusable status flag
    uint64_t warned_scans = 0;   // published with a device warning
    uint64_t resyncs = 0;        // stream searches after garbage or a torn packet

    Counters operator+(const Counters& o) const;
  };
  using OnScan = std::function<void(LaserScan scan)>;

  ScanStream(NegotiatedSettings settings, bool publish_incomplete)
      : assembler_(settings, publish_incomplete) {}

  // The bytes one read returned at `wall` (the host's wall clock). Calls
  // `on_scan` for each scan they complete, in order, with acquisition_time
  // on the host's wall clock.
  void Add(absl::Span<const uint8_t> bytes, absl::Time wall, const OnScan& on_scan);

  Counters counters() const;
  // What differed in the latest mismatched packet, the flags of the latest
  // flagged scan and the warnings of the latest published one (empty: none).
  const std::string& last_mismatch() const { return assembler_.last_mismatch(); }
  std::string last_flagged() const;
  std::string warnings() const;

 private:
  StreamFramer framer_;
  ScanAssembler assembler_;
  SensorClock clock_;
  uint64_t packets_ = 0, invalid_ = 0;
  std::vector<uint8_t> packet_;
};

}  // namespace legd::r2000
