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

using Made = absl::StatusOr<std::unique_ptr<MotorInterface>>;

// A bare word with no options: `set` marks its (empty) options message.
MotorKind Word(const char* word, v1::MotorsConfig::DriverCase config_case,
               void (*set)(v1::MotorsConfig*), std::function<Made(MotorContext)> create) {
  MotorKind k;
  k.name = word;
  k.form = word;
  k.config_case = config_case;
  k.parse = [word, set](const std::string& uri, v1::MotorsConfig* config) -> absl::Status {
    if (uri != word)
      return absl::InvalidArgumentError(
          absl::StrCat("'", uri, "': ", word, " takes nothing after it"));
    set(config);
    return absl::OkStatus();
  };
  k.create = [create](const v1::MotorsConfig&, MotorContext context) {
    return create(std::move(context));
  };
  return k;
}

}  // namespace

absl::Status MotorRegistry::Register(MotorKind kind) {
  const std::string name = kind.name;
  const v1::MotorsConfig::DriverCase config_case = kind.config_case;
  std::string form = kind.form;
  return kinds_.Register(name, config_case, v1::MotorsConfig::DRIVER_NOT_SET, std::move(form),
                         std::move(kind));
}

absl::Status MotorRegistry::ParseUri(const std::string& uri, v1::MotorsConfig* config) const {
  config->clear_driver();
  const MotorKind* kind = kinds_.Find(KindOf(uri));
  if (kind == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", uri, "' is not supported (want ", absl::StrJoin(Forms(), ", "), ")"));
  }
  return kind->parse(uri, config);
}

absl::StatusOr<std::unique_ptr<MotorInterface>> MotorRegistry::Create(
    const v1::MotorsConfig& config, MotorContext context) const {
  const MotorKind* kind = kinds_.FindCase(config.driver_case());
  if (kind == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("no motor kind for config case ", config.driver_case()));
  }
  return kind->create(config, std::move(context));
}

absl::Status RegisterGenericMotors(MotorRegistry* registry) {
  if (auto s = registry->Register(Word(
          "none", v1::MotorsConfig::kNone, [](v1::MotorsConfig* c) { c->mutable_none(); },
          [](MotorContext) -> Made { return std::make_unique<NoMotors>(); }));
      !s.ok()) {
    return s;
  }
  if (auto s = registry->Register(Word(
          "sim", v1::MotorsConfig::kSim, [](v1::MotorsConfig* c) { c->mutable_sim(); },
          [](MotorContext c) -> Made {
            if (c.simulated == nullptr) {
              return absl::InvalidArgumentError(
                  "sim moves the simulated robot and needs a sim:// lidar");
            }
            return std::move(c.simulated);
          }));
      !s.ok()) {
    return s;
  }
  return registry->Register(Word(
      "auto", v1::MotorsConfig::kAutomatic, [](v1::MotorsConfig* c) { c->mutable_automatic(); },
      [](MotorContext c) -> Made {
        if (c.simulated != nullptr) return std::move(c.simulated);
        return std::make_unique<NoMotors>();
      }));
}

}  // namespace legd::motors
