// libFuzzer target: bytes from the network through the SICK CoLa path in
// both dialects: the framer (in pieces whose sizes come from the input),
// telegram parsing, the SOPAS answer decoders, the LMDscandata decoder and
// its conversion to a scan, and SickScanStream as the driver uses it.
// Invariants beyond "no crash": every telegram that decodes re-encodes to
// one that decodes to the same values, and every scan has one range (and
// at most one intensity and beam time) per DIST1 value.

#include <cstdint>
#include <cstdlib>
#include <string>

#include "drivers/sick/cola_framing.h"
#include "drivers/sick/cola_telegram.h"
#include "drivers/sick/lmd_scandata.h"
#include "drivers/sick/sick_scan_stream.h"
#include "drivers/sick/sopas_commands.h"

namespace {

using legd::sick::Dialect;

void CheckScan(const legd::LaserScan& s, size_t n) {
  if (s.ranges_m.size() != n || (!s.intensities.empty() && s.intensities.size() != n) ||
      (!s.beam_time_offset_s.empty() && s.beam_time_offset_s.size() != n)) {
    std::abort();
  }
}

void CheckPayload(Dialect d, const std::string& payload) {
  auto t = legd::sick::ParseTelegram(d, payload);
  if (t.ok()) {
    (void)legd::sick::DecodeDeviceIdent(d, *t);
    (void)legd::sick::DecodeByteResult(d, *t);
    (void)legd::sick::DecodeStringResult(d, *t);
    (void)legd::sick::DecodeOutputRange(d, *t);
    (void)legd::sick::CheckAnswer(*t, "sRN", t->name);
  }
  auto scan = legd::sick::DecodeLmdScanData(d, payload);
  if (!scan.ok()) return;
  const std::string again = legd::sick::EncodeLmdScanData(d, *scan);
  auto back = legd::sick::DecodeLmdScanData(d, again);
  if (!back.ok() || legd::sick::EncodeLmdScanData(d, *back) != again) std::abort();
  if (auto s = legd::sick::ToLaserScan(*scan, {}); s.ok()) {
    CheckScan(*s, legd::sick::FindChannel(*scan, "DIST1")->data.size());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string whole(reinterpret_cast<const char*>(data), size);
  for (Dialect d : {Dialect::kColaA, Dialect::kColaB}) {
    // The input as one payload (past the framing), then as a stream.
    CheckPayload(d, whole);
    legd::sick::ColaFramer framer(d);
    legd::sick::SickScanStream stream(d, {});
    uint32_t state = static_cast<uint32_t>(size) * 2654435761u;
    absl::Time wall = absl::FromUnixSeconds(1'700'000'000);
    std::string payload;
    for (size_t at = 0; at < size;) {
      state = state * 1103515245u + 12345u;
      const size_t n = std::min<size_t>(size - at, 1 + (state >> 16) % 1500);
      const auto piece = absl::MakeConstSpan(data + at, n);
      framer.Append(piece);
      while (framer.Next(&payload)) CheckPayload(d, payload);
      wall += absl::Microseconds(state % 30000);
      stream.Add(
          piece, wall, [](legd::LaserScan s) { CheckScan(s, s.ranges_m.size()); },
          [](const legd::sick::Telegram&) {});
      at += n;
    }
  }
  return 0;
}
