#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "drivers/r2000/emulator/r2000_emulator.h"

namespace legd::r2000 {

// Parses "split_writes,garbage=0.1,udp_drop=0.05,udp_reorder=0.1,v100,stall,
// ignore_feeds,unreachable"
// (any subset, "" or "none" for none). Probabilities must lie in 0..1; an
// unknown name is INVALID_ARGUMENT listing the known ones.
absl::StatusOr<EmulatorFaults> ParseEmulatorFaults(const std::string& text);

}  // namespace legd::r2000
