#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/r2000/scan_packet.h"
#include "server/perception/laser_scan.h"

namespace legd::r2000 {

// Builds scans from packets (device-protocols.md §A9): points go to
// first_index.., a scan is published as soon as all num_points_scan points
// are in, and angles come from the packets' first_angle, never from
// extrapolating the rounded angular_increment. Packets may arrive in any
// order within the two newest scans (UDP reorders, also across a scan
// boundary); a packet older than that is late and dropped. A scan that is
// still incomplete when a third one begins is dropped (the default, as
// P+F's own driver does) or published with NaN for the missing points.
// scan_number wraps at 65535; a repeated packet_number restarts its scan,
// and a jump back by more than two scans restarts everything (a reboot).
class ScanAssembler {
 public:
  explicit ScanAssembler(bool publish_incomplete = false) : publish_incomplete_(publish_incomplete) {}

  // Adds a packet; returns a scan when one completes (or, with
  // publish_incomplete, when a partial one is given up).
  std::optional<perception::LaserScan> Add(const ScanPacket& packet);

  uint64_t complete_scans() const { return complete_; }
  uint64_t incomplete_scans() const { return incomplete_; }
  // Packets never seen: gaps inside scans and whole scans skipped, estimated
  // from the largest packet seen.
  uint64_t lost_packets() const { return lost_; }
  // Packets that do not fit their scan (first_index + n > num_points_scan)
  // or that belong to a scan already given up.
  uint64_t rejected_packets() const { return rejected_; }

 private:
  struct Slot {
    bool active = false;
    bool joined_late = false;  // the first scan seen, possibly joined mid-way
    PacketHeader first;        // first packet seen of this scan
    std::vector<bool> seen;    // by packet_number
    std::vector<float> ranges;
    std::vector<float> intensities;
    size_t received = 0;
    // (first_index, first_angle) of the lowest- and highest-indexed packets,
    // so the increment is measured across the scan.
    uint16_t lo_index = 0, hi_index = 0;
    int32_t lo_angle = 0, hi_angle = 0;
  };

  void Begin(Slot* slot, const ScanPacket& p);
  std::optional<perception::LaserScan> GiveUp(Slot* slot);
  perception::LaserScan Finish(Slot* slot);
  uint64_t PacketsFor(size_t points) const;

  bool publish_incomplete_;
  std::array<Slot, 2> slots_;
  bool have_newest_ = false;
  uint16_t newest_scan_number_ = 0;
  size_t points_per_packet_ = 0;
  uint64_t complete_ = 0, incomplete_ = 0, lost_ = 0, rejected_ = 0;
};

}  // namespace legd::r2000
