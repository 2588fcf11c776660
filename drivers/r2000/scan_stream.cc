#include "drivers/r2000/scan_stream.h"

#include <optional>

#include "drivers/r2000/scan_status.h"

namespace legd::r2000 {

ScanStream::Counters ScanStream::Counters::operator+(const Counters& o) const {
  Counters c;
  c.packets = packets + o.packets;
  c.invalid_packets = invalid_packets + o.invalid_packets;
  c.mismatched_packets = mismatched_packets + o.mismatched_packets;
  c.lost_packets = lost_packets + o.lost_packets;
  c.incomplete_scans = incomplete_scans + o.incomplete_scans;
  c.flagged_scans = flagged_scans + o.flagged_scans;
  c.warned_scans = warned_scans + o.warned_scans;
  c.resyncs = resyncs + o.resyncs;
  return c;
}

void ScanStream::Add(absl::Span<const uint8_t> bytes, absl::Time wall, const OnScan& on_scan) {
  framer_.Append(bytes);
  while (framer_.Next(&packet_)) {
    ++packets_;
    auto p = ParseScanPacket(packet_);
    if (!p.ok()) {
      ++invalid_;
      continue;
    }
    // Each packet's time is mapped to the host as it arrives, so that a
    // scan whose packets straddle a step of the sensor's clock is stamped
    // by the mapping its first packet had, not by the one after the step
    // (which would date it the size of the step away from its neighbours).
    const double sensor_s = p->header.timestamp_s();
    clock_.Observe(sensor_s, wall);
    std::optional<LaserScan> scan = assembler_.Add(*p, clock_.ToHost(sensor_s, wall));
    if (scan) on_scan(std::move(*scan));
  }
}

ScanStream::Counters ScanStream::counters() const {
  Counters c;
  c.packets = packets_;
  c.invalid_packets = invalid_;
  c.mismatched_packets = assembler_.mismatched_packets();
  c.lost_packets = assembler_.lost_packets();
  c.incomplete_scans = assembler_.incomplete_scans();
  c.flagged_scans = assembler_.flagged_scans();
  c.warned_scans = assembler_.warned_scans();
  c.resyncs = framer_.resyncs();
  return c;
}

std::string ScanStream::last_flagged() const {
  return DescribeStatus(assembler_.last_flagged_status());
}

std::string ScanStream::warnings() const { return DescribeStatus(assembler_.warnings()); }

}  // namespace legd::r2000
