#include "drivers/r2000/emulator/packet_generator.h"

#include <algorithm>
#include <cmath>

namespace legd::r2000 {

int PointsPerPacket(PacketType type) { return type == PacketType::kB ? 221 : 332; }

std::vector<ScanPacket> MakeScanPackets(const ScanOutputSettings& s, uint16_t scan_number,
                                        uint64_t timestamp_raw, const std::vector<float>& ranges_m,
                                        const std::vector<float>& amplitudes) {
  const int samples = s.samples_per_scan;
  const double step = 3600000.0 / samples * (s.clockwise ? -1 : 1);  // 1/10000 degree
  // The beam nearest start_angle, counted in the scan direction.
  const double from_ccw0 = s.start_angle + 1800000.0;
  const int first_beam = static_cast<int>(std::lround(from_ccw0 / std::abs(step))) % samples;
  const int n_scan = s.max_num_points_scan > 0 ? std::min(s.max_num_points_scan, samples) : samples;
  const int per_packet = PointsPerPacket(s.packet_type);
  const double dt_s = 1.0 / (static_cast<double>(s.scan_frequency_hz) * samples);
  std::vector<ScanPacket> out;
  for (int first = 0, number = 1; first < n_scan; first += per_packet, ++number) {
    const int n = std::min(per_packet, n_scan - first);
    ScanPacket p;
    PacketHeader& h = p.header;
    h.type = s.packet_type;
    h.header_size = s.header_size;
    h.packet_size = static_cast<uint32_t>(s.header_size + n * BytesPerPoint(s.packet_type));
    h.scan_number = scan_number;
    h.packet_number = static_cast<uint16_t>(number);
    h.timestamp_raw = timestamp_raw + static_cast<uint64_t>(first * dt_s * 4294967296.0);
    h.status_flags = s.status_flags;
    h.scan_frequency_mhz = static_cast<uint32_t>(s.scan_frequency_hz * 1000);
    h.num_points_scan = static_cast<uint16_t>(n_scan);
    h.num_points_packet = static_cast<uint16_t>(n);
    h.first_index = static_cast<uint16_t>(first);
    // The sensor's own rounding: integer 1/10000 degree, wrapped to ±180°.
    double angle =
        std::remainder(first_beam * std::abs(step) - 1800000.0 + first * step, 3600000.0);
    if (angle >= 1800000.0) angle -= 3600000.0;
    h.first_angle = static_cast<int32_t>(std::lround(angle));
    h.angular_increment = static_cast<int32_t>(std::lround(step));
    for (int k = 0; k < n; ++k) {
      int beam = (first_beam + (s.clockwise ? -(first + k) : first + k)) % samples;
      if (beam < 0) beam += samples;
      const float r = ranges_m[beam];
      const bool echo = std::isfinite(r) && r > 0;
      const uint32_t mm = echo ? static_cast<uint32_t>(std::lround(r * 1000.0f)) : 0;
      const uint16_t amp =
          echo ? static_cast<uint16_t>(std::clamp(amplitudes[beam], 32.0f, 4095.0f)) : 6;
      switch (s.packet_type) {
        case PacketType::kA:
          p.distance_mm.push_back(echo ? mm : 0xFFFFFFFFu);
          break;
        case PacketType::kB:
          p.distance_mm.push_back(echo ? mm : 0xFFFFFFFFu);
          p.amplitude.push_back(amp);
          break;
        case PacketType::kC:
          p.distance_mm.push_back(echo ? std::min<uint32_t>(mm, 0xFFFFEu) : 0xFFFFFu);
          p.amplitude.push_back(amp);
          break;
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace legd::r2000
