#pragma once

#include <cstdint>
#include <vector>

#include "drivers/r2000/scan_packet.h"

namespace legd::r2000 {

// How one handle wants its scans (device-protocols.md §A4) and how the
// device currently scans.
struct ScanOutputSettings {
  PacketType packet_type = PacketType::kC;
  uint16_t header_size = 76;  // 60 for protocol 1.00
  int samples_per_scan = 3600;
  int scan_frequency_hz = 35;
  bool clockwise = false;
  int32_t start_angle = -1800000;  // 1/10000 degree
  int max_num_points_scan = 0;     // 0: the whole scan
  uint32_t status_flags = 0;
};

// Points per full packet: what fits in 1404 bytes after a 76-byte header
// (332 for A and C as in the real capture; 221 for B).
int PointsPerPacket(PacketType type);

// Cuts one scan into packets the way the sensor does. `ranges_m` and
// `amplitudes` hold samples_per_scan beams counter-clockwise from -180°
// (NaN range: no echo); output starts at start_angle, runs in the scan
// direction and stops after max_num_points_scan points. `timestamp_raw` is
// the NTP time of the scan's first point; each packet carries its own.
std::vector<ScanPacket> MakeScanPackets(const ScanOutputSettings& settings, uint16_t scan_number,
                                        uint64_t timestamp_raw, const std::vector<float>& ranges_m,
                                        const std::vector<float>& amplitudes);

}  // namespace legd::r2000
