#pragma once

#include <memory>
#include <string>

#include "drivers/motors/motor_interface.h"
#include "sim/sim_scene.h"

namespace legd::sim {

// The simulated robot's wheels: commanded speeds move the robot in the
// world the simulated LiDAR scans, closing the loop. Shares the scene, so
// the motor loop may outlive the source that renders it.
class SimMotors final : public motors::MotorInterface {
 public:
  explicit SimMotors(std::shared_ptr<SimScene> scene) : scene_(std::move(scene)) {}
  absl::Status SetWheelSpeeds(double left_mps, double right_mps) override {
    scene_->SetWheelSpeeds(left_mps, right_mps);
    return absl::OkStatus();
  }
  std::string Describe() const override { return "sim (the simulated robot)"; }

 private:
  const std::shared_ptr<SimScene> scene_;
};

}  // namespace legd::sim
