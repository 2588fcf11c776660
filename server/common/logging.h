#pragma once

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "legd/v1/config.pb.h"
#include "spdlog/logger.h"

namespace legd::common {

// One spdlog logger per component ("rpc", "metrics", ...), all writing to the
// same stderr sink with the same pattern, so every line names its component.
std::shared_ptr<spdlog::logger> GetLogger(const std::string& component);

// Sets the level of every component logger, present and future.
void SetLogLevel(v1::LogLevel level);

// Parses "trace", "debug", "info", "warn", "error" or "off".
absl::Status ParseLogLevel(absl::string_view text, v1::LogLevel* level);

}  // namespace legd::common
