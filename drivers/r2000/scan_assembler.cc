#include "drivers/r2000/scan_assembler.h"

#include <cmath>
#include <limits>

namespace legd::r2000 {
namespace {

constexpr double kTenThousandthDegToRad = M_PI / 180.0 / 10000.0;

}  // namespace

uint64_t ScanAssembler::PacketsFor(size_t points) const {
  const size_t per = points_per_packet_ > 0 ? points_per_packet_ : 1;
  return (points + per - 1) / per;
}

void ScanAssembler::Begin(const ScanPacket& p) {
  const PacketHeader& h = p.header;
  if (have_previous_) {
    // Whole scans skipped between the previous one and this one.
    const uint16_t gap = static_cast<uint16_t>(h.scan_number - previous_scan_number_);
    if (gap > 1 && gap < 0x8000) lost_ += (gap - 1) * PacketsFor(h.num_points_scan);
  }
  have_previous_ = true;
  previous_scan_number_ = h.scan_number;
  active_ = true;
  first_ = h;
  seen_.assign(1, false);
  ranges_.assign(h.num_points_scan, std::numeric_limits<float>::quiet_NaN());
  intensities_.assign(p.amplitude.empty() ? 0 : h.num_points_scan, 0.0f);
  received_ = 0;
  lo_index_ = hi_index_ = h.first_index;
  lo_angle_ = hi_angle_ = h.first_angle;
}

perception::LaserScan ScanAssembler::Finish() {
  perception::LaserScan s;
  s.sequence = first_.scan_number;
  // Sensor clock (NTP 32.32), not host time: mapping it needs an offset
  // estimate, which the live source adds.
  s.acquisition_time = absl::UnixEpoch() + absl::Seconds(first_.timestamp_s());
  double inc_tenk;
  if (hi_index_ != lo_index_) {
    // Measured across the scan from two packets' first_angle: exact to
    // 1e-4 degree, unlike the rounded per-packet angular_increment.
    inc_tenk = static_cast<double>(hi_angle_ - lo_angle_) / (hi_index_ - lo_index_);
  } else if (first_.num_points_scan > 0 &&
             std::abs(first_.angular_increment) * first_.num_points_scan > 3590000) {
    inc_tenk = (first_.angular_increment < 0 ? -3600000.0 : 3600000.0) / first_.num_points_scan;
  } else {
    inc_tenk = first_.angular_increment;
  }
  s.angle_increment_rad = inc_tenk * kTenThousandthDegToRad;
  s.angle_min_rad = (lo_angle_ - inc_tenk * lo_index_) * kTenThousandthDegToRad;
  s.range_min_m = 0;
  s.range_max_m = 100;  // beyond the R2000's 30 m; invalid returns are NaN already
  s.ranges_m = std::move(ranges_);
  s.intensities = std::move(intensities_);
  if (first_.scan_frequency_mhz > 0 && first_.num_points_scan > 0) {
    const double dt = 1000.0 / first_.scan_frequency_mhz / first_.num_points_scan;
    s.beam_time_offset_s.resize(s.ranges_m.size());
    for (size_t i = 0; i < s.ranges_m.size(); ++i) s.beam_time_offset_s[i] = static_cast<float>(i * dt);
  }
  active_ = false;
  received_ = 0;
  return s;
}

std::optional<perception::LaserScan> ScanAssembler::Add(const ScanPacket& p) {
  const PacketHeader& h = p.header;
  if (static_cast<size_t>(h.first_index) + p.distance_mm.size() > h.num_points_scan) {
    ++rejected_;
    return std::nullopt;
  }
  std::optional<perception::LaserScan> out;
  const bool repeated = active_ && h.packet_number < seen_.size() && seen_[h.packet_number];
  if (active_ && (h.scan_number != first_.scan_number ||
                  h.num_points_scan != first_.num_points_scan || repeated)) {
    // The scan being built never completed.
    ++incomplete_;
    // A scan joined in the middle (the first after start-up) lost nothing.
    const bool joined_late = !counted_first_ && !(seen_.size() > 1 && seen_[1]);
    if (!joined_late) lost_ += PacketsFor(first_.num_points_scan - received_);
    if (publish_incomplete_) out = Finish();
    active_ = false;
  }
  if (!active_) {
    if (have_previous_) counted_first_ = true;
    Begin(p);
  }
  if (h.packet_number >= seen_.size()) seen_.resize(h.packet_number + 1u, false);
  seen_[h.packet_number] = true;
  points_per_packet_ = std::max(points_per_packet_, p.distance_mm.size());
  for (size_t i = 0; i < p.distance_mm.size(); ++i) {
    const size_t k = h.first_index + i;
    ranges_[k] = PointRangeM(p, i);
    if (!intensities_.empty() && i < p.amplitude.size()) intensities_[k] = p.amplitude[i];
  }
  received_ += p.distance_mm.size();
  if (h.first_index < lo_index_) {
    lo_index_ = h.first_index;
    lo_angle_ = h.first_angle;
  }
  if (h.first_index > hi_index_) {
    hi_index_ = h.first_index;
    hi_angle_ = h.first_angle;
  }
  if (received_ >= first_.num_points_scan) {
    ++complete_;
    return Finish();
  }
  return out;
}

}  // namespace legd::r2000
