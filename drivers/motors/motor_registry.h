#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "base/kind_registry.h"
#include "drivers/motors/motor_interface.h"

namespace legd::motors {

// What a motor kind gets from the daemon to build one driver.
struct MotorContext {
  // The motors of the world the scan source simulates, or null when it
  // simulates none (ScanSourceInterface::SimulatedMotors).
  std::unique_ptr<MotorInterface> simulated;
};

// The motor-driver kinds, each under a name: a URI scheme ("roboclaw" for
// roboclaw://DEVICE?...) or a bare word ("none", "sim", "auto"). The daemon
// looks the name up and never knows the kinds (drivers/builtin registers
// them).
class MotorRegistry {
 public:
  // INVALID_ARGUMENT for a URI the kind cannot take; a device that cannot
  // be opened fails with its own code.
  using Factory =
      std::function<absl::StatusOr<std::unique_ptr<MotorInterface>>(const std::string& uri, MotorContext context)>;

  // `form` is the URI's shape for messages. ALREADY_EXISTS for a name
  // registered twice (a programming error).
  absl::Status Register(const std::string& name, std::string form, Factory factory) {
    return kinds_.Register(name, std::move(form), std::move(factory));
  }
  // INVALID_ARGUMENT naming every registered form for an unknown name.
  absl::StatusOr<std::unique_ptr<MotorInterface>> Create(const std::string& uri, MotorContext context) const;
  std::vector<std::string> Forms() const { return kinds_.Forms(); }

 private:
  KindRegistry<Factory> kinds_;
};

// "none" (commands go nowhere), "sim" (the simulated robot; needs a source
// that simulates one) and "auto" (the simulated robot when there is one,
// else none).
absl::Status RegisterGenericMotors(MotorRegistry* registry);

}  // namespace legd::motors
