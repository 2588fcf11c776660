#include "server/common/logging.h"

#include <mutex>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace legd::common {
namespace {

spdlog::level::level_enum ToSpdlog(v1::LogLevel level) {
  switch (level) {
    case v1::LOG_LEVEL_TRACE:
      return spdlog::level::trace;
    case v1::LOG_LEVEL_DEBUG:
      return spdlog::level::debug;
    case v1::LOG_LEVEL_WARN:
      return spdlog::level::warn;
    case v1::LOG_LEVEL_ERROR:
      return spdlog::level::err;
    case v1::LOG_LEVEL_OFF:
      return spdlog::level::off;
    case v1::LOG_LEVEL_INFO:
    case v1::LOG_LEVEL_UNSPECIFIED:
      return spdlog::level::info;
  }
  return spdlog::level::info;
}

std::mutex& RegistryMutex() {
  static std::mutex mu;
  return mu;
}

}  // namespace

std::shared_ptr<spdlog::logger> GetLogger(const std::string& component) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  if (auto existing = spdlog::get(component)) return existing;
  // stderr keeps stdout free for the heartbeat and for machine-readable output.
  auto logger = spdlog::stderr_color_mt(component);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%-5l%$ [%n] %v");
  logger->set_level(spdlog::get_level());
  return logger;
}

void SetLogLevel(v1::LogLevel level) {
  // spdlog::set_level applies to all registered loggers and becomes the
  // default that GetLogger copies into new ones.
  spdlog::set_level(ToSpdlog(level));
}

absl::Status ParseLogLevel(absl::string_view text, v1::LogLevel* level) {
  const std::string name = absl::AsciiStrToUpper(text);
  v1::LogLevel parsed;
  if (!v1::LogLevel_Parse(absl::StrCat("LOG_LEVEL_", name), &parsed) ||
      parsed == v1::LOG_LEVEL_UNSPECIFIED) {
    return absl::InvalidArgumentError(absl::StrCat(
        "unknown log level '", text, "' (want trace, debug, info, warn, error or off)"));
  }
  *level = parsed;
  return absl::OkStatus();
}

}  // namespace legd::common
