#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/laser_scan.h"
#include "drivers/r2000/packet_check.h"
#include "drivers/r2000/scan_packet.h"

namespace legd::r2000 {

// Builds scans from packets (device-protocols.md §A9): points go to
// first_index.., a scan is published as soon as all num_points_scan points
// are in, and angles come from the packets' first_angle, never from
// extrapolating the rounded angular_increment. Packets may arrive in any
// order within the two newest scans (UDP reorders, also across a scan
// boundary); a packet older than that is late and dropped. A scan that is
// still incomplete when the scan two after it begins is given up: dropped
// (the default, as P+F's own driver does) or published with NaN for the
// missing points.
// scan_number wraps at 65535; a repeated packet_number restarts its scan,
// and a jump back by more than two scans restarts everything (a reboot).
//
// Only what the sensor was configured for is believed: a packet scanned
// with other settings (CheckPacket) is dropped before it reaches a scan,
// and a scan any of whose packets carries an unusable status flag
// (scan_status.h) is dropped whole, complete or not. The first scan after
// the start, when legd joined it part-way (its first beam never came), is
// never published, even with publish_incomplete: it is not a scan the
// sensor lost, it is one legd only saw the end of.
//
// A scan's acquisition_time is the time of its first beam (index 0),
// whatever order its packets came in: the time of the lowest-indexed
// packet, less index x the negotiated beam interval when that packet is not
// the first (a published partial scan). A packet's time is the one the
// caller gives with it (the live source maps each packet's sensor time to
// the host as it arrives, so a scan across a step of the sensor's clock
// keeps a host time consistent with its neighbours); without one, the
// packet's own sensor time. Beam offsets come from the negotiated
// frequency, never from a packet's header.
class ScanAssembler {
 public:
  explicit ScanAssembler(NegotiatedSettings settings, bool publish_incomplete = false)
      : settings_(settings), publish_incomplete_(publish_incomplete) {}

  // Adds a packet; returns a scan when one completes (or, with
  // publish_incomplete, when a partial one is given up).
  std::optional<LaserScan> Add(const ScanPacket& packet);
  // The same, `packet_time` being the time of the packet's first point.
  std::optional<LaserScan> Add(const ScanPacket& packet, absl::Time packet_time);

  uint64_t complete_scans() const { return complete_; }
  // Given up before all their points came (including the partial scan
  // joined at the start).
  uint64_t incomplete_scans() const { return incomplete_; }
  // Packets scanned with other settings than the negotiated ones, and what
  // differed in the latest.
  uint64_t mismatched_packets() const { return mismatched_; }
  const std::string& last_mismatch() const { return last_mismatch_; }
  // Scans dropped for an unusable status flag, and the flags of the latest.
  uint64_t flagged_scans() const { return flagged_; }
  uint32_t last_flagged_status() const { return last_flagged_status_; }
  // Scans published with a warning flag; the warnings of the latest scan
  // published (0 once one comes without).
  uint64_t warned_scans() const { return warned_; }
  uint32_t warnings() const { return warnings_; }
  // Packets never seen: gaps inside scans and whole scans skipped, estimated
  // from the largest packet seen.
  uint64_t lost_packets() const { return lost_; }
  // Packets that do not fit their scan (first_index + n > num_points_scan)
  // or that belong to a scan already given up.
  uint64_t rejected_packets() const { return rejected_; }

 private:
  struct Slot {
    bool active = false;
    bool first_after_start = false;  // the first scan seen, possibly joined mid-way
    bool has_first_beam = false;     // a packet with first_index 0 came
    PacketHeader first;              // first packet seen of this scan
    std::vector<bool> seen;          // by packet_number
    std::vector<float> ranges;
    std::vector<float> intensities;
    size_t received = 0;
    uint32_t status = 0;  // status_flags of all its packets, OR'd
    // (first_index, first_angle) of the lowest- and highest-indexed packets,
    // so the increment is measured across the scan, and the lowest one's
    // time for the scan's.
    uint16_t lo_index = 0, hi_index = 0;
    int32_t lo_angle = 0, hi_angle = 0;
    absl::Time lo_time;
  };

  bool Matches(const PacketHeader& h);
  // The slot `p` belongs in, beginning a scan if need be; a scan given up
  // on the way goes to `given_up`. Null for a late packet.
  Slot* SlotFor(const ScanPacket& p, absl::Time t, std::optional<LaserScan>* given_up);
  void Keep(std::optional<LaserScan> given_up, std::optional<LaserScan>* out);
  void Begin(Slot* slot, const ScanPacket& p, absl::Time t);
  void Place(Slot* slot, const ScanPacket& p, absl::Time t);
  std::optional<LaserScan> GiveUp(Slot* slot);
  std::optional<LaserScan> Publish(Slot* slot);
  LaserScan Finish(Slot* slot);
  uint64_t PacketsFor(size_t points) const;

  const NegotiatedSettings settings_;
  const bool publish_incomplete_;
  std::array<Slot, 2> slots_;
  bool have_newest_ = false;
  uint16_t newest_scan_number_ = 0;
  size_t points_per_packet_ = 0;
  uint64_t complete_ = 0, incomplete_ = 0, lost_ = 0, rejected_ = 0;
  uint64_t mismatched_ = 0, flagged_ = 0, warned_ = 0;
  std::string last_mismatch_;
  uint32_t last_flagged_status_ = 0, warnings_ = 0;
};

}  // namespace legd::r2000
