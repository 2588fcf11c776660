#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "legd/v1/leg_model.pb.h"

namespace legd {

// Reads and checks a leg model file (see perception/model_codec.h): a missing
// file is NOT_FOUND, a truncated or corrupt one DATA_LOSS, another format
// version FAILED_PRECONDITION; every message names the path.
absl::StatusOr<v1::LegModel> ReadLegModelFile(const std::string& path);

// Writes atomically (temp file + rename), so a reader never sees half a model.
absl::Status WriteLegModelFile(const std::string& path, const v1::LegModel& model);

}  // namespace legd
