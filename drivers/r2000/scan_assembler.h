#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/r2000/scan_packet.h"
#include "server/perception/laser_scan.h"

namespace legd::r2000 {

// Builds scans from packets (device-protocols.md §A9): points go to
// first_index.., a scan ends when all num_points_scan points are in, and a
// new scan_number (wrapping at 65535), a repeated packet_number or a changed
// num_points_scan supersedes the one being built. Packets of one scan may
// arrive in any order (UDP reorders). Angles come from the packets'
// first_angle, never from extrapolating the rounded angular_increment.
// A superseded incomplete scan is dropped (the default, as P+F's own driver
// does) or published with NaN for the missing points.
class ScanAssembler {
 public:
  explicit ScanAssembler(bool publish_incomplete = false) : publish_incomplete_(publish_incomplete) {}

  // Adds a packet; returns a scan when one is complete (or, with
  // publish_incomplete, when a partial one is superseded).
  std::optional<perception::LaserScan> Add(const ScanPacket& packet);

  uint64_t complete_scans() const { return complete_; }
  uint64_t incomplete_scans() const { return incomplete_; }
  // Packets never seen: gaps inside scans and whole scans skipped, estimated
  // from the largest packet seen.
  uint64_t lost_packets() const { return lost_; }
  // Packets that do not fit their scan (first_index + n > num_points_scan).
  uint64_t rejected_packets() const { return rejected_; }

 private:
  void Begin(const ScanPacket& p);
  perception::LaserScan Finish();
  uint64_t PacketsFor(size_t points) const;

  bool publish_incomplete_;
  bool active_ = false;
  bool have_previous_ = false;
  bool counted_first_ = false;  // the first scan since construction is over
  uint16_t previous_scan_number_ = 0;
  PacketHeader first_;          // first packet seen of the current scan
  std::vector<bool> seen_;      // by packet_number
  std::vector<float> ranges_;
  std::vector<float> intensities_;
  size_t received_ = 0;
  size_t points_per_packet_ = 0;
  // (first_index, first_angle) of the lowest- and highest-indexed packets, so
  // the increment is measured across the scan.
  uint16_t lo_index_ = 0, hi_index_ = 0;
  int32_t lo_angle_ = 0, hi_angle_ = 0;
  uint64_t complete_ = 0, incomplete_ = 0, lost_ = 0, rejected_ = 0;
};

}  // namespace legd::r2000
