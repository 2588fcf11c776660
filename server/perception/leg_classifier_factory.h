#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "legd/v1/leg_model.pb.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/leg_classifier_interface.h"

namespace legd::perception {

// Whether a classifier of `kind` runs on a trained model (every kind but
// the rule-based geometric one): the one place that says so.
bool ClassifierNeedsModel(v1::ClassifierKind kind);

// The classifier the config asks for. `model` is required for every kind but
// geometric and must be of that kind (a dwsvdd config with an svdd model is an
// error, not a silent substitution).
absl::StatusOr<std::unique_ptr<LegClassifierInterface>> CreateLegClassifier(
    const v1::ClassifierConfig& config, const v1::LegModel* model);

// "geometric", "svdd", "dwsvdd", "default": the names tools take on their
// command lines and the model files' stems in models/.
absl::StatusOr<v1::ClassifierKind> ClassifierKindFromName(absl::string_view name);
std::string ClassifierName(v1::ClassifierKind kind);

}  // namespace legd::perception
