#include "drivers/r2000/scan_assembler.h"

#include <cmath>
#include <limits>

namespace legd::r2000 {
namespace {

constexpr double kTenThousandthDegToRad = M_PI / 180.0 / 10000.0;

}  // namespace

perception::LaserScan ScanAssembler::Finish() {
  perception::LaserScan s;
  s.sequence = first_.scan_number;
  // Sensor clock (NTP 32.32), not host time: mapping it needs an offset
  // estimate, which the live source adds.
  s.acquisition_time = absl::UnixEpoch() + absl::Seconds(first_.timestamp_s());
  double inc_tenk;
  if (ref1_index_ != ref0_index_) {
    // Measured across the scan from two packets' first_angle: exact to
    // 1e-4 degree, unlike the rounded per-packet angular_increment.
    inc_tenk = static_cast<double>(ref1_angle_ - ref0_angle_) / (ref1_index_ - ref0_index_);
  } else if (first_.num_points_scan > 0 && std::abs(first_.angular_increment) * first_.num_points_scan > 3590000) {
    inc_tenk = (first_.angular_increment < 0 ? -3600000.0 : 3600000.0) / first_.num_points_scan;
  } else {
    inc_tenk = first_.angular_increment;
  }
  s.angle_increment_rad = inc_tenk * kTenThousandthDegToRad;
  s.angle_min_rad = (ref0_angle_ - inc_tenk * ref0_index_) * kTenThousandthDegToRad;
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
  std::optional<perception::LaserScan> out;
  const bool new_scan = !active_ || h.packet_number == 1 || h.scan_number != first_.scan_number ||
                        h.num_points_scan != first_.num_points_scan;
  if (new_scan && active_) {
    // The previous scan never completed.
    ++incomplete_;
    lost_ += 1;  // at least one packet
    if (publish_incomplete_) out = Finish();
    active_ = false;
  }
  if (new_scan) {
    if (h.packet_number != 1) {
      // Joined mid-scan: its start is lost.
      ++lost_;
      if (!publish_incomplete_) return out;  // wait for the next packet 1
    }
    active_ = true;
    first_ = h;
    ranges_.assign(h.num_points_scan, std::numeric_limits<float>::quiet_NaN());
    intensities_.assign(p.amplitude.empty() ? 0 : h.num_points_scan, 0.0f);
    received_ = 0;
    ref0_index_ = ref1_index_ = h.first_index;
    ref0_angle_ = ref1_angle_ = h.first_angle;
  } else if (h.packet_number != last_.packet_number + 1) {
    lost_ += h.packet_number > last_.packet_number ? h.packet_number - last_.packet_number - 1 : 1;
  }
  last_ = h;
  for (size_t i = 0; i < p.distance_mm.size(); ++i) {
    const size_t k = h.first_index + i;
    ranges_[k] = PointRangeM(p, i);
    if (!intensities_.empty()) intensities_[k] = p.amplitude[i];
  }
  received_ += p.distance_mm.size();
  if (h.first_index != ref0_index_) {
    ref1_index_ = h.first_index;
    ref1_angle_ = h.first_angle;
  }
  if (static_cast<size_t>(h.first_index) + p.distance_mm.size() == h.num_points_scan) {
    if (received_ == h.num_points_scan) {
      ++complete_;
      return Finish();
    }
    ++incomplete_;
    if (publish_incomplete_) return Finish();
    active_ = false;
  }
  return out;
}

}  // namespace legd::r2000
