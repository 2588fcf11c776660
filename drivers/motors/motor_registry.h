#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "base/kind_registry.h"
#include "drivers/motors/motor_interface.h"
#include "legd/v1/config.pb.h"

namespace legd::motors {

// What a motor kind gets from the daemon to build one driver.
struct MotorContext {
  // The motors of the world the scan source simulates, or null when it
  // simulates none (ScanSourceInterface::SimulatedMotors).
  std::unique_ptr<MotorInterface> simulated;
};

// One motor kind: its name (a URI scheme, "roboclaw" for
// roboclaw://DEVICE?..., or a bare word: "none", "sim", "auto"), the case
// of its typed options in MotorsConfig's `driver`, how its URI becomes
// them (types only; ranges are the schema's rules) and how they become a
// driver.
struct MotorKind {
  std::string name;
  std::string form;  // for messages
  v1::MotorsConfig::DriverCase config_case = v1::MotorsConfig::DRIVER_NOT_SET;
  std::function<absl::Status(const std::string& uri, v1::MotorsConfig* config)> parse;
  // INVALID_ARGUMENT for options the kind cannot take; a device that
  // cannot be opened fails with its own code.
  std::function<absl::StatusOr<std::unique_ptr<MotorInterface>>(const v1::MotorsConfig& config,
                                                                MotorContext context)>
      create;
};

// The motor kinds. The daemon turns --motors into typed options with
// ParseUri and builds the driver with Create; it never knows the kinds
// (drivers/builtin registers them).
class MotorRegistry {
 public:
  // ALREADY_EXISTS for a name or config case registered twice.
  absl::Status Register(MotorKind kind);
  // INVALID_ARGUMENT naming every registered form for an unknown kind.
  absl::Status ParseUri(const std::string& uri, v1::MotorsConfig* config) const;
  // INVALID_ARGUMENT for options that name no registered kind.
  absl::StatusOr<std::unique_ptr<MotorInterface>> Create(const v1::MotorsConfig& config,
                                                         MotorContext context) const;
  std::vector<std::string> Forms() const { return kinds_.Forms(); }

 private:
  KindRegistry<MotorKind, v1::MotorsConfig::DriverCase> kinds_;
};

// "none" (commands go nowhere), "sim" (the simulated robot; needs a source
// that simulates one) and "auto" (the simulated robot when there is one,
// else none).
absl::Status RegisterGenericMotors(MotorRegistry* registry);

}  // namespace legd::motors
