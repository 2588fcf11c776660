#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/r2000/scan_packet.h"
#include "server/perception/laser_scan.h"

namespace legd::r2000 {

// Builds scans from packets (device-protocols.md §A9): points go to
// first_index.., a new scan starts at packet_number 1 or when scan_number
// changes (wrapping at 65535), angles come from each packet's first_angle.
// An incomplete scan is dropped (the default, as P+F's own driver does) or
// published with NaN for the missing points.
class ScanAssembler {
 public:
  explicit ScanAssembler(bool publish_incomplete = false) : publish_incomplete_(publish_incomplete) {}

  // Adds a packet; returns a scan when one is complete (or, with
  // publish_incomplete, when a partial one is superseded).
  std::optional<perception::LaserScan> Add(const ScanPacket& packet);

  uint64_t complete_scans() const { return complete_; }
  uint64_t incomplete_scans() const { return incomplete_; }
  uint64_t lost_packets() const { return lost_; }

 private:
  perception::LaserScan Finish();

  bool publish_incomplete_;
  bool active_ = false;
  PacketHeader first_;          // first packet seen of the current scan
  PacketHeader last_;           // latest packet of the current scan
  std::vector<float> ranges_;
  std::vector<float> intensities_;
  size_t received_ = 0;
  // Angle reference: (first_index, first_angle) of the first and of the
  // latest packet, so the increment is measured across the scan.
  uint16_t ref0_index_ = 0, ref1_index_ = 0;
  int32_t ref0_angle_ = 0, ref1_angle_ = 0;
  uint64_t complete_ = 0, incomplete_ = 0, lost_ = 0;
};

}  // namespace legd::r2000
