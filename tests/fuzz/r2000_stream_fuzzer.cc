// libFuzzer target: bytes from the network through the R2000 scan stream
// (framer, packet parser, settings check, scan assembler, sensor clock), as
// the TCP and UDP paths use it. Invariants beyond "no crash": every packet
// that parses re-encodes to bytes that parse to the same header and points,
// and every scan published has the negotiated number of beams.

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "drivers/r2000/scan_packet.h"
#include "drivers/r2000/scan_stream.h"
#include "drivers/r2000/stream_framer.h"

namespace {

using legd::r2000::ScanPacket;

void CheckRoundTrip(const ScanPacket& p) {
  const std::string bytes = legd::r2000::EncodeScanPacket(p);
  auto again = legd::r2000::ParseScanPacket(
      absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  if (!again.ok() || again->header.first_index != p.header.first_index ||
      again->header.scan_number != p.header.scan_number || again->distance_mm != p.distance_mm ||
      again->amplitude != p.amplitude) {
    std::abort();
  }
}

// The settings the stream is checked against: the captures' (40 Hz x 5040,
// so the seeds reach the assembler), or those of the input's first packet
// (so that any header's geometry reaches it too).
legd::r2000::NegotiatedSettings SettingsFor(const uint8_t* data, size_t size) {
  legd::r2000::NegotiatedSettings s{40, 5040};
  if (size % 3 != 0) return s;
  if (auto p = legd::r2000::ParseScanPacket(absl::MakeConstSpan(data, size)); p.ok()) {
    s.scan_frequency_hz = static_cast<int>(p->header.scan_frequency_mhz / 1000);
    s.samples_per_scan = p->header.num_points_scan;
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // UDP: the whole input is one datagram; TCP: framed from the stream.
  if (auto p = legd::r2000::ParseScanPacket(absl::MakeConstSpan(data, size)); p.ok())
    CheckRoundTrip(*p);
  legd::r2000::StreamFramer framer;
  framer.Append(absl::MakeConstSpan(data, size));
  std::vector<uint8_t> packet;
  while (framer.Next(&packet)) {
    if (auto p = legd::r2000::ParseScanPacket(packet); p.ok()) CheckRoundTrip(*p);
  }

  // TCP: the input arrives in pieces whose sizes and arrival times come from
  // the input itself.
  const legd::r2000::NegotiatedSettings settings = SettingsFor(data, size);
  legd::r2000::ScanStream stream(settings, /*publish_incomplete=*/size % 2 == 1);
  size_t at = 0;
  uint32_t state = static_cast<uint32_t>(size) * 2654435761u;
  absl::Time wall = absl::FromUnixSeconds(1'700'000'000);
  while (at < size) {
    state = state * 1103515245u + 12345u;
    const size_t n = std::min<size_t>(size - at, 1 + (state >> 16) % 1500);
    wall += absl::Microseconds(state % 30000);
    stream.Add(absl::MakeConstSpan(data + at, n), wall, [&](legd::LaserScan scan) {
      if (scan.ranges_m.size() != static_cast<size_t>(settings.samples_per_scan)) std::abort();
    });
    at += n;
  }
  return 0;
}
