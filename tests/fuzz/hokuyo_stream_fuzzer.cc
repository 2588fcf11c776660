// libFuzzer target: bytes from the network through the Hokuyo SCIP layer as
// the driver decodes them - the framer, the reply parser, the VV/PP/II and
// MD/ME decoders and HokuyoStream (echo check, clock unwrap and mapping).
// Invariants beyond "no crash": every reply that parses re-encodes to bytes
// that parse to the same reply, every value codes round trip, and every
// scan published has the command's number of beams with each range NaN,
// within DMIN..DMAX, or +inf when above-DMAX values are taken as free.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "drivers/hokuyo/hokuyo_stream.h"
#include "drivers/hokuyo/scip_codec.h"
#include "drivers/hokuyo/scip_framer.h"
#include "drivers/hokuyo/scip_reply.h"

namespace {

using legd::hokuyo::ScipReply;

void CheckRoundTrip(const ScipReply& r) {
  const std::string bytes = legd::hokuyo::EncodeScipReply(r);
  auto again = legd::hokuyo::ParseScipReply(
      absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  if (!again.ok() || again->echo != r.echo || again->status != r.status || again->lines != r.lines)
    std::abort();
}

// The decoders a driver runs on a reply of this kind.
void Decode(const ScipReply& r, const legd::hokuyo::ScanCommand& command) {
  (void)legd::hokuyo::ParseVersionInfo(r);
  (void)legd::hokuyo::ParseKeyValues(r);
  auto params = legd::hokuyo::ParseSensorParameters(r);
  if (params.ok() && !(params->dmin_mm < params->dmax_mm && params->amin <= params->amax))
    std::abort();
  if (auto raw = legd::hokuyo::DecodeScanReply(r, command); raw.ok()) {
    if (raw->distance_mm.size() != command.values()) std::abort();
    for (uint32_t v : raw->distance_mm) {
      if (legd::hokuyo::DecodeScipValue(legd::hokuyo::EncodeScipValue(v, 3)).value_or(~0u) != v)
        std::abort();
    }
  }
}

// The command the stream is checked against, from the input's first byte
// (a printable one, so that the seeds still frame): MD or ME, and the
// cluster count; bit 3 takes values above DMAX as free space.
legd::hokuyo::ScanCommand CommandFor(const uint8_t* data, size_t size) {
  legd::hokuyo::ScanCommand c;
  if (size == 0) return c;
  c.intensities = data[0] & 1;
  c.cluster = 1 + (data[0] >> 1) % 3;
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const legd::hokuyo::ScanCommand command = CommandFor(data, size);
  // The whole input as one block, then framed as a stream.
  if (auto r = legd::hokuyo::ParseScipReply(absl::MakeConstSpan(data, size)); r.ok()) {
    CheckRoundTrip(*r);
    Decode(*r, command);
  }
  legd::hokuyo::ScipFramer framer;
  framer.Append(absl::MakeConstSpan(data, size));
  std::string block;
  while (framer.Next(&block)) {
    auto r = legd::hokuyo::ParseScipReply(
        absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(block.data()), block.size()));
    if (r.ok()) {
      CheckRoundTrip(*r);
      Decode(*r, command);
    }
  }

  // The stream in pieces whose sizes and arrival times come from the input.
  const legd::hokuyo::SensorParameters params;  // a UST-10LX's
  const bool above_dmax_is_free = size > 0 && (data[0] & 8) != 0;
  legd::hokuyo::HokuyoStream stream(params, command, above_dmax_is_free);
  size_t at = 0;
  uint32_t state = static_cast<uint32_t>(size) * 2654435761u;
  absl::Time wall = absl::FromUnixSeconds(1'700'000'000);
  while (at < size) {
    state = state * 1103515245u + 12345u;
    const size_t n = std::min<size_t>(size - at, 1 + (state >> 16) % 1500);
    wall += absl::Microseconds(state % 40000);
    stream.Add(absl::MakeConstSpan(data + at, n), wall, [&](legd::LaserScan scan) {
      if (scan.ranges_m.size() != command.values()) std::abort();
      for (float r : scan.ranges_m) {
        if (std::isnan(r) || (above_dmax_is_free && std::isinf(r) && r > 0)) continue;
        if (!(r >= params.dmin_mm / 1000.0f - 1e-6f && r <= params.dmax_mm / 1000.0f + 1e-3f)) {
          std::abort();
        }
      }
    });
    at += n;
  }
  return 0;
}
