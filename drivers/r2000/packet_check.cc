#include "drivers/r2000/packet_check.h"

#include <cstdint>
#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace legd::r2000 {
namespace {

constexpr int64_t kFullCircleTenThousandthDeg = 3600000;

}  // namespace

double NegotiatedSettings::beam_interval_s() const {
  if (scan_frequency_hz <= 0 || samples_per_scan <= 0) return 0;
  return 1.0 / (static_cast<double>(scan_frequency_hz) * samples_per_scan);
}

PacketCheck CheckPacket(const PacketHeader& h, const NegotiatedSettings& s) {
  if (int64_t{h.scan_frequency_mhz} != int64_t{s.scan_frequency_hz} * 1000)
    return PacketCheck::kScanFrequency;
  if (int64_t{h.num_points_scan} != s.samples_per_scan) return PacketCheck::kPointsPerScan;
  // |increment| x samples within one increment unit of a full circle, so
  // that any rounding of 360° / samples to an integer passes (floor or
  // nearest) and nothing a whole unit off does. In 64 bits: a hostile
  // packet's increment may be anything.
  const int64_t circle = std::llabs(int64_t{h.angular_increment}) * s.samples_per_scan;
  if (std::llabs(circle - kFullCircleTenThousandthDeg) >= s.samples_per_scan) {
    return PacketCheck::kAngularIncrement;
  }
  return PacketCheck::kMatches;
}

std::string DescribeMismatch(PacketCheck check, const PacketHeader& h,
                             const NegotiatedSettings& s) {
  switch (check) {
    case PacketCheck::kMatches:
      return "";
    case PacketCheck::kScanFrequency:
      return absl::StrCat("scan_frequency ", h.scan_frequency_mhz, " mHz, not ",
                          int64_t{s.scan_frequency_hz} * 1000);
    case PacketCheck::kPointsPerScan:
      return absl::StrCat("num_points_scan ", h.num_points_scan, ", not ", s.samples_per_scan);
    case PacketCheck::kAngularIncrement:
      return absl::StrFormat(
          "angular_increment %d, not ±%.2f", h.angular_increment,
          s.samples_per_scan > 0
              ? static_cast<double>(kFullCircleTenThousandthDeg) / s.samples_per_scan
              : 0.0);
  }
  return "";
}

}  // namespace legd::r2000
