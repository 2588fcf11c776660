#pragma once

#include <string>

#include "drivers/motors/motor_interface.h"
#include "sim/sim_scene.h"

namespace legd::sim {

// The simulated robot's wheels: commanded speeds move the robot in the
// world the simulated LiDAR scans, closing the loop.
class SimMotors final : public motors::MotorInterface {
 public:
  explicit SimMotors(SimScene* scene) : scene_(scene) {}
  absl::Status SetWheelSpeeds(double left_mps, double right_mps) override {
    scene_->SetWheelSpeeds(left_mps, right_mps);
    return absl::OkStatus();
  }
  std::string Describe() const override { return "sim (the simulated robot)"; }

 private:
  SimScene* scene_;
};

}  // namespace legd::sim
