#pragma once

#include <string>

#include "absl/status/status.h"
#include "drivers/motors/motor_registry.h"
#include "drivers/source/source_registry.h"

namespace legd::builtin {

// Every scan-source kind legd ships, one registration line each: a new
// kind is a folder with its source, one line here and its library in
// drivers/builtin/CMakeLists.txt.
absl::Status RegisterBuiltinSources(source::SourceRegistry* registry);
// `uri` into `source`'s typed options with the shipped kinds
// (SourceRegistry::ParseUri): what the daemon's config loader is given.
absl::Status ParseBuiltinSourceUri(const std::string& uri, v1::SourceConfig* source);
// Every motor kind legd ships, likewise.
absl::Status RegisterBuiltinMotors(motors::MotorRegistry* registry);
// `uri` into `motors`' typed options with the shipped kinds.
absl::Status ParseBuiltinMotorUri(const std::string& uri, v1::MotorsConfig* motors);

}  // namespace legd::builtin
