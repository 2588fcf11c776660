#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "legd/v1/leg_model.pb.h"

namespace legd::perception {

// The on-disk form of a LegModel: a 16-byte little-endian header
//   "LGDM" | format version (u32) | payload length (u32) | CRC-32 of payload (u32)
// then the binary LegModel. The length and checksum catch truncated and
// corrupted files that protobuf alone would often parse into a wrong model.
inline constexpr uint32_t kLegModelFormatVersion = 1;

std::string EncodeLegModel(const v1::LegModel& model);

// DATA_LOSS for a short, corrupt or non-model input; FAILED_PRECONDITION for
// a model of another format version. Messages say which and what was found.
absl::StatusOr<v1::LegModel> DecodeLegModel(absl::Span<const uint8_t> bytes);

}  // namespace legd::perception
