#pragma once

#include <string>
#include <utility>
#include <vector>

#include "legd/v1/config.pb.h"
#include "server/perception/leg_classifier_interface.h"

namespace legd::bench {

// The daemon's default perception settings.
v1::PerceptionConfig DefaultPerception();

// The shipped classifiers, loaded once from LEGD_MODELS_DIR (default
// "models"), in the order geometric, svdd, dwsvdd, default; exits with a
// message when one does not load.
const std::vector<std::pair<std::string, const perception::LegClassifierInterface*>>&
ShippedClassifiers();

// An environment variable, or `fallback` when unset or empty.
std::string EnvOr(const char* name, const char* fallback);

}  // namespace legd::bench
