#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/hokuyo/scan_command.h"
#include "drivers/hokuyo/scip_codec.h"
#include "drivers/hokuyo/scip_reply.h"
#include "drivers/r2000/emulator/scan_scene.h"

namespace legd::hokuyo {

// What a sensor sends for one scan of `command` (§C4): the echo with the
// remaining count in place of the requested one (and the tag), `status`
// (99 for a scan), the 4-character timestamp and the values cut into
// 64-character blocks. Pure, for the emulator and for tests.
ScipReply MakeScanReply(const ScanCommand& command, const std::string& tag, int remaining,
                        uint32_t timestamp_ms, const std::vector<uint32_t>& distance_mm,
                        const std::vector<uint32_t>& intensity, const std::string& status = "99");

// Distances (and intensities) of `command`'s steps as a sensor with
// `params` sees `scene` (r2000::ScanSceneInterface renders `ares` beams
// round the full circle from −180°). A cluster reports the smallest valid value
// of its steps (§C3). No echo, or farther than DMAX, is the value 65533 a real
// UST-10LX reportedly sends (§C8 ◐); nearer than DMIN is 1, an error code.
struct RenderedScan {
  std::vector<uint32_t> distance_mm;
  std::vector<uint32_t> intensity;
};
RenderedScan RenderScan(r2000::ScanSceneInterface* scene, double time_s, uint16_t scan_number,
                        const SensorParameters& params, const ScanCommand& command);

inline constexpr uint32_t kNoEchoMm = 65533;

}  // namespace legd::hokuyo
