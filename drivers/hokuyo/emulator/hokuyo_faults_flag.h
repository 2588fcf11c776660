#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "drivers/hokuyo/emulator/hokuyo_emulator.h"

namespace legd::hokuyo {

// Parses "split_writes,garbage=0.1,bad_checksum=0.02,error_status=0.02,
// error_code=50,stall,timestamp_offset_ms=16776000" (any subset, "" or
// "none" for none). Probabilities must lie in 0..1, error_code must be two
// SCIP characters other than 99 and 00, the offset below 2^24; an unknown
// name is INVALID_ARGUMENT listing the known ones.
absl::StatusOr<HokuyoFaults> ParseHokuyoFaults(const std::string& text);

}  // namespace legd::hokuyo
