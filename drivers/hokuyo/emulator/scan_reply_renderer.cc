#include "drivers/hokuyo/emulator/scan_reply_renderer.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace legd::hokuyo {
namespace {

uint32_t Millimetres(float range_m, const SensorParameters& p) {
  if (!std::isfinite(range_m) || range_m * 1000.0f > static_cast<float>(p.dmax_mm))
    return kNoEchoMm;
  const auto mm = static_cast<uint32_t>(std::lround(std::max(0.0f, range_m) * 1000.0f));
  return mm < static_cast<uint32_t>(p.dmin_mm) ? 1 : mm;
}

}  // namespace

ScipReply MakeScanReply(const ScanCommand& command, const std::string& tag, int remaining,
                        uint32_t timestamp_ms, const std::vector<uint32_t>& distance_mm,
                        const std::vector<uint32_t>& intensity, const std::string& status) {
  ScipReply r;
  r.echo =
      absl::StrFormat("%s%02d%s%s", command.EchoPrefix(), remaining, tag.empty() ? "" : ";", tag);
  r.status = status;
  if (status != "99") return r;  // an error reply carries no data
  r.lines.push_back(EncodeScipValue(timestamp_ms & 0xFFFFFF, 4));
  std::string payload;
  payload.reserve(distance_mm.size() * command.chars_per_value());
  for (size_t j = 0; j < distance_mm.size(); ++j) {
    payload += EncodeScipValue(distance_mm[j], 3);
    if (command.intensities) payload += EncodeScipValue(j < intensity.size() ? intensity[j] : 0, 3);
  }
  for (std::string& block : SplitScipPayload(payload)) r.lines.push_back(std::move(block));
  return r;
}

RenderedScan RenderScan(r2000::ScanSceneInterface* scene, double time_s, uint16_t scan_number,
                        const SensorParameters& params, const ScanCommand& command) {
  std::vector<float> ranges, amplitudes;
  scene->Render(time_s, scan_number, params.ares, &ranges, &amplitudes);
  // Step s looks at (s − AFRT)·2π/ARES; the scene's beam i at −π + i·2π/ARES.
  const auto beam = [&](int step) {
    const int i =
        ((step - params.afrt + params.ares / 2) % params.ares + params.ares) % params.ares;
    return static_cast<size_t>(i);
  };
  RenderedScan out;
  const int cluster = command.cluster_or_one();
  const auto valid = [&](uint32_t v) {
    return v >= static_cast<uint32_t>(params.dmin_mm) && v <= static_cast<uint32_t>(params.dmax_mm);
  };
  for (int first = command.start_step; first <= command.end_step; first += cluster) {
    uint32_t d = kNoEchoMm, e = 0;
    for (int s = first; s < first + cluster && s <= command.end_step; ++s) {
      const size_t i = beam(s);
      const uint32_t v = i < ranges.size() ? Millimetres(ranges[i], params) : kNoEchoMm;
      // The smallest valid value; a group of errors only keeps its first (✘).
      if (s == first || (valid(v) && (!valid(d) || v < d))) {
        d = v;
        e = i < amplitudes.size() ? static_cast<uint32_t>(std::max(0.0f, amplitudes[i])) : 0;
      }
    }
    out.distance_mm.push_back(d);
    if (command.intensities) out.intensity.push_back(e);
  }
  return out;
}

}  // namespace legd::hokuyo
