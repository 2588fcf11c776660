#include "drivers/r2000/scan_packet.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "absl/strings/str_cat.h"

namespace legd::r2000 {
namespace {

// Reads at an offset the caller has checked against the span's size. Through
// data() rather than operator[], because a header-only packet's payload
// starts one past the last byte (a valid pointer, not a valid index).
template <typename T>
T Read(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // little-endian host assumed (x86, ARM)
  return v;
}

template <typename T>
void Write(std::string* out, size_t offset, T v) {
  std::memcpy(out->data() + offset, &v, sizeof(T));
}

}  // namespace

size_t BytesPerPoint(PacketType type) { return type == PacketType::kB ? 6 : 4; }

absl::StatusOr<ScanPacket> ParseScanPacket(absl::Span<const uint8_t> b) {
  const auto bad = [](const std::string& why) {
    return absl::DataLossError(absl::StrCat("R2000 packet: ", why));
  };
  if (b.size() < kMinHeaderSize)
    return bad(absl::StrCat(b.size(), " bytes, shorter than a header"));
  if (Read<uint16_t>(b.data() + 0) != kMagic) return bad("bad magic");
  const uint16_t type = Read<uint16_t>(b.data() + 2);
  if (type != 0x41 && type != 0x42 && type != 0x43)
    return bad(absl::StrCat("unknown type 0x", absl::Hex(type)));
  ScanPacket p;
  PacketHeader& h = p.header;
  h.type = static_cast<PacketType>(type);
  h.packet_size = Read<uint32_t>(b.data() + 4);
  h.header_size = Read<uint16_t>(b.data() + 8);
  if (h.packet_size > kMaxPacketSize || h.packet_size > b.size()) {
    return bad(absl::StrCat("packet_size ", h.packet_size, " with ", b.size(), " bytes"));
  }
  if (h.header_size < kMinHeaderSize || h.header_size > h.packet_size) {
    return bad(absl::StrCat("header_size ", h.header_size, " outside [60, packet_size]"));
  }
  h.scan_number = Read<uint16_t>(b.data() + 10);
  h.packet_number = Read<uint16_t>(b.data() + 12);
  h.timestamp_raw = Read<uint64_t>(b.data() + 14);
  h.timestamp_sync = Read<uint64_t>(b.data() + 22);
  h.status_flags = Read<uint32_t>(b.data() + 30);
  h.scan_frequency_mhz = Read<uint32_t>(b.data() + 34);
  h.num_points_scan = Read<uint16_t>(b.data() + 38);
  h.num_points_packet = Read<uint16_t>(b.data() + 40);
  h.first_index = Read<uint16_t>(b.data() + 42);
  h.first_angle = Read<int32_t>(b.data() + 44);
  h.angular_increment = Read<int32_t>(b.data() + 48);
  h.iq_input = Read<uint32_t>(b.data() + 52);
  h.iq_overload = Read<uint32_t>(b.data() + 56);
  if (h.header_size >= 76) {
    h.iq_timestamp_raw = Read<uint64_t>(b.data() + 60);
    h.iq_timestamp_sync = Read<uint64_t>(b.data() + 68);
  }
  const size_t bpp = BytesPerPoint(h.type);
  const size_t n = h.num_points_packet;
  if (h.header_size + n * bpp > h.packet_size) {
    return bad(absl::StrCat(n, " points of ", bpp, " bytes do not fit in ",
                            h.packet_size - h.header_size, " payload bytes"));
  }
  if (static_cast<size_t>(h.first_index) + n > h.num_points_scan) {
    return bad(absl::StrCat("points ", h.first_index, "..", h.first_index + n,
                            " beyond the scan's ", h.num_points_scan));
  }
  p.distance_mm.resize(n);
  if (h.type != PacketType::kA) p.amplitude.resize(n);
  const uint8_t* q = b.data() + h.header_size;
  for (size_t i = 0; i < n; ++i, q += bpp) {
    if (h.type == PacketType::kC) {
      const uint32_t v = Read<uint32_t>(q);
      p.distance_mm[i] = v & 0xFFFFF;
      p.amplitude[i] = static_cast<uint16_t>(v >> 20);
    } else {
      p.distance_mm[i] = Read<uint32_t>(q);
      if (h.type == PacketType::kB) p.amplitude[i] = Read<uint16_t>(q + 4);
    }
  }
  return p;
}

std::string EncodeScanPacket(const ScanPacket& p) {
  const PacketHeader& h = p.header;
  const size_t needed = h.header_size + p.distance_mm.size() * BytesPerPoint(h.type);
  std::string out(std::max<size_t>(h.packet_size, needed), '\0');
  Write<uint16_t>(&out, 0, kMagic);
  Write<uint16_t>(&out, 2, static_cast<uint16_t>(h.type));
  Write<uint32_t>(&out, 4, static_cast<uint32_t>(out.size()));
  Write<uint16_t>(&out, 8, h.header_size);
  Write<uint16_t>(&out, 10, h.scan_number);
  Write<uint16_t>(&out, 12, h.packet_number);
  Write<uint64_t>(&out, 14, h.timestamp_raw);
  Write<uint64_t>(&out, 22, h.timestamp_sync);
  Write<uint32_t>(&out, 30, h.status_flags);
  Write<uint32_t>(&out, 34, h.scan_frequency_mhz);
  Write<uint16_t>(&out, 38, h.num_points_scan);
  Write<uint16_t>(&out, 40, static_cast<uint16_t>(p.distance_mm.size()));
  Write<uint16_t>(&out, 42, h.first_index);
  Write<int32_t>(&out, 44, h.first_angle);
  Write<int32_t>(&out, 48, h.angular_increment);
  Write<uint32_t>(&out, 52, h.iq_input);
  Write<uint32_t>(&out, 56, h.iq_overload);
  if (h.header_size >= 76) {
    Write<uint64_t>(&out, 60, h.iq_timestamp_raw);
    Write<uint64_t>(&out, 68, h.iq_timestamp_sync);
  }
  const size_t bpp = BytesPerPoint(h.type);
  for (size_t i = 0; i < p.distance_mm.size(); ++i) {
    const size_t off = h.header_size + i * bpp;
    if (h.type == PacketType::kC) {
      Write<uint32_t>(&out, off,
                      (p.distance_mm[i] & 0xFFFFF) | (static_cast<uint32_t>(p.amplitude[i]) << 20));
    } else {
      Write<uint32_t>(&out, off, p.distance_mm[i]);
      if (h.type == PacketType::kB) Write<uint16_t>(&out, off + 4, p.amplitude[i]);
    }
  }
  return out;
}

float PointRangeM(const ScanPacket& p, size_t i) {
  const uint32_t d = p.distance_mm[i];
  const bool no_echo = p.header.type == PacketType::kC ? d == 0xFFFFF : d == 0xFFFFFFFFu;
  // No echo: nothing within range (free space). An amplitude below 32
  // marks an error or undefined point: unknown.
  if (no_echo) return std::numeric_limits<float>::infinity();
  if (!p.amplitude.empty() && p.amplitude[i] < 32) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(d) * 0.001f;
}

}  // namespace legd::r2000
