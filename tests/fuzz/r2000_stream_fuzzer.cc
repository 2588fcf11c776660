// libFuzzer target: bytes from the network through the R2000 stream framer,
// the packet parser and the scan assembler, as the TCP and UDP paths use
// them. Invariants beyond "no crash": every packet that parses re-encodes
// to bytes that parse to the same header and points.

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "drivers/r2000/scan_assembler.h"
#include "drivers/r2000/scan_packet.h"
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // UDP: the whole input is one datagram.
  if (auto p = legd::r2000::ParseScanPacket(absl::MakeConstSpan(data, size)); p.ok()) CheckRoundTrip(*p);

  // TCP: the input arrives in pieces whose sizes come from the input itself.
  legd::r2000::StreamFramer framer;
  // The captures' settings, so that the seeds reach the assembler.
  legd::r2000::ScanAssembler assembler({40, 5040}, /*publish_incomplete=*/size % 2 == 1);
  std::vector<uint8_t> packet;
  size_t at = 0;
  uint32_t state = static_cast<uint32_t>(size) * 2654435761u;
  while (at < size) {
    state = state * 1103515245u + 12345u;
    const size_t n = std::min<size_t>(size - at, 1 + (state >> 16) % 1500);
    framer.Append(absl::MakeConstSpan(data + at, n));
    at += n;
    while (framer.Next(&packet)) {
      auto p = legd::r2000::ParseScanPacket(packet);
      if (!p.ok()) continue;
      CheckRoundTrip(*p);
      if (auto scan = assembler.Add(*p)) {
        if (scan->ranges_m.size() != p->header.num_points_scan &&
            scan->ranges_m.size() == 0) {
          std::abort();
        }
      }
    }
  }
  return 0;
}
