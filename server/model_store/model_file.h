#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "legd/v1/leg_model.pb.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/leg_classifier_interface.h"

namespace legd::model_store {

// Reads and checks a leg model file (see perception/model_codec.h): a missing
// file is NOT_FOUND, a truncated or corrupt one DATA_LOSS, another format
// version FAILED_PRECONDITION; every message names the path.
absl::StatusOr<v1::LegModel> ReadLegModelFile(const std::string& path);

// The model shipped for `kind` (models/<kind>.legmodel of this build,
// compiled in).
absl::StatusOr<v1::LegModel> BuiltInLegModel(v1::ClassifierKind kind);

// The classifier `config` asks for, with its model read from
// config.model_path, or the built-in one when that is empty (geometric needs
// none). File errors keep their code and are prefixed
// "perception.classifier.model_path: ".
absl::StatusOr<std::unique_ptr<perception::LegClassifierInterface>> LoadLegClassifier(
    const v1::ClassifierConfig& config);

// Writes atomically (temp file + rename), so a reader never sees half a model.
absl::Status WriteLegModelFile(const std::string& path, const v1::LegModel& model);

}  // namespace legd::model_store
