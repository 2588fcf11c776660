#pragma once

#include <string>

#include "drivers/r2000/scan_packet.h"

namespace legd::r2000 {

// The scan settings legd set on the sensor for a session (set_parameter
// scan_frequency and samples_per_scan, device-protocols.md §A6, §A7).
struct NegotiatedSettings {
  int scan_frequency_hz = 0;
  int samples_per_scan = 0;

  // Time between two beams, 1 / (frequency x samples) (§A9.6); 0 while
  // either is unset.
  double beam_interval_s() const;
};

enum class PacketCheck { kMatches, kScanFrequency, kPointsPerScan, kAngularIncrement };

// Whether a packet was scanned with the negotiated settings: its
// scan_frequency (mHz, the set value, §A8) equal to the frequency set, its
// num_points_scan equal to the samples set (legd asks for no start angle,
// point limit or filter, so a full scan is what it configured), and its
// angular_increment 360° / samples in either direction, within the one unit
// the device's integer rounding may cost (714 for 714.2857 at 5040
// samples). A packet that fails was scanned under settings legd did not
// make (another client's set_parameter, a filter that decimates): its
// beams would be placed at the wrong angles and times.
PacketCheck CheckPacket(const PacketHeader& header, const NegotiatedSettings& settings);

// What differs, for the status detail: "scan_frequency 50000 mHz, not
// 40000", "num_points_scan 3600, not 5040", "angular_increment 1000, not
// ±714.29". Empty for kMatches.
std::string DescribeMismatch(PacketCheck check, const PacketHeader& header,
                             const NegotiatedSettings& settings);

}  // namespace legd::r2000
