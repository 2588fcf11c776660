#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace legd::r2000 {

// One R2000 scan-data packet (device-protocols.md §A8): little-endian,
// packed, header of `header_size` bytes (60 in protocol 1.00, 76 now), then
// points of type A (u32 mm), B (u32 mm + u16 amplitude) or C (u32 packed:
// 20-bit mm, 12-bit amplitude).
inline constexpr uint16_t kMagic = 0xA25C;
inline constexpr size_t kMinHeaderSize = 60;
inline constexpr size_t kMaxPacketSize = 64 * 1024;

enum class PacketType : uint16_t { kA = 0x41, kB = 0x42, kC = 0x43 };

// Bits of status_flags (device-protocols.md §A8).
enum StatusFlag : uint32_t {
  kScanDataInfo = 1u << 0,
  kNewSettings = 1u << 1,
  kInvalidData = 1u << 2,
  kUnstableRotation = 1u << 3,
  kSkippedPackets = 1u << 4,
  kDeviceWarning = 1u << 8,
  kLensContaminationWarning = 1u << 9,
  kLowTemperatureWarning = 1u << 10,
  kHighTemperatureWarning = 1u << 11,
  kDeviceOverloadWarning = 1u << 12,
  kDeviceError = 1u << 16,
  kLensContaminationError = 1u << 17,
  kLowTemperatureError = 1u << 18,
  kHighTemperatureError = 1u << 19,
  kDeviceOverloadError = 1u << 20,
  kDeviceDefect = 1u << 30,
};

struct PacketHeader {
  PacketType type = PacketType::kC;
  uint32_t packet_size = 0;
  uint16_t header_size = 76;
  uint16_t scan_number = 0;
  uint16_t packet_number = 0;
  uint64_t timestamp_raw = 0;  // NTP 32.32, time of this packet's first point
  uint64_t timestamp_sync = 0;
  uint32_t status_flags = 0;
  uint32_t scan_frequency_mhz = 0;  // milli-hertz
  uint16_t num_points_scan = 0;
  uint16_t num_points_packet = 0;
  uint16_t first_index = 0;
  int32_t first_angle = 0;        // 1/10000 degree
  int32_t angular_increment = 0;  // 1/10000 degree, negative for clockwise
  uint32_t iq_input = 0;
  uint32_t iq_overload = 0;
  uint64_t iq_timestamp_raw = 0;  // only with header_size >= 76
  uint64_t iq_timestamp_sync = 0;

  double timestamp_s() const { return static_cast<double>(timestamp_raw) / 4294967296.0; }
};

struct ScanPacket {
  PacketHeader header;
  std::vector<uint32_t> distance_mm;  // raw, sentinels included
  std::vector<uint16_t> amplitude;    // empty for type A
};

size_t BytesPerPoint(PacketType type);

// Parses one complete packet. Sizes are checked before anything is read;
// fields are copied out with memcpy. DATA_LOSS names what is wrong.
absl::StatusOr<ScanPacket> ParseScanPacket(absl::Span<const uint8_t> bytes);

// The inverse: header_size and packet_size are taken from the header, points
// from the vectors; the header's bytes past the known fields (padding) are 0.
std::string EncodeScanPacket(const ScanPacket& packet);

// Range of point i in metres; +inf for "no echo" (0xFFFFFFFF for A/B,
// 0xFFFFF for C: nothing within range) and NaN for amplitudes below 32
// (error or undefined point: unknown).
float PointRangeM(const ScanPacket& packet, size_t i);

}  // namespace legd::r2000
