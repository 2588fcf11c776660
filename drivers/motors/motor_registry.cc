#include "drivers/motors/motor_registry.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace legd::motors {
namespace {

// "roboclaw:///dev/ttyACM0?..." is kind "roboclaw"; "none" is kind "none".
std::string KindOf(const std::string& uri) {
  const size_t sep = uri.find("://");
  return sep == std::string::npos ? uri : uri.substr(0, sep);
}

}  // namespace

absl::StatusOr<std::unique_ptr<MotorInterface>> MotorRegistry::Create(const std::string& uri,
                                                                      MotorContext context) const {
  const Factory* factory = kinds_.Find(KindOf(uri));
  if (factory == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", uri, "' is not supported (want ", absl::StrJoin(Forms(), ", "), ")"));
  }
  return (*factory)(uri, std::move(context));
}

absl::Status RegisterGenericMotors(MotorRegistry* registry) {
  using Made = absl::StatusOr<std::unique_ptr<MotorInterface>>;
  if (auto s = registry->Register("none", "none", [](const std::string&, MotorContext) -> Made {
        return std::make_unique<NoMotors>();
      });
      !s.ok()) {
    return s;
  }
  if (auto s = registry->Register("sim", "sim", [](const std::string&, MotorContext c) -> Made {
    if (c.simulated == nullptr) {
      return absl::InvalidArgumentError("sim moves the simulated robot and needs a sim:// lidar");
    }
    return std::move(c.simulated);
  });
      !s.ok()) {
    return s;
  }
  return registry->Register("auto", "auto", [](const std::string&, MotorContext c) -> Made {
    if (c.simulated != nullptr) return std::move(c.simulated);
    return std::make_unique<NoMotors>();
  });
}

}  // namespace legd::motors
