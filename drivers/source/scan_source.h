#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "base/scan_frame.h"
#include "drivers/motors/motor_interface.h"
#include "legd/v1/daemon.pb.h"

namespace legd {

// A scan source: delivers frames (scan, optional odometry pose, optional
// ground truth) on its own thread until stopped. The pipeline cannot tell a
// bag, a capture or a live sensor apart.
class ScanSourceInterface {
 public:
  using FrameCallback = std::function<void(const ScanFrame& frame, size_t index)>;
  // The "source" component's state and a one-line detail.
  using StateCallback = std::function<void(v1::ComponentState state, const std::string& detail)>;

  virtual ~ScanSourceInterface() = default;
  virtual void Start() = 0;
  // Returns promptly, also in the middle of a wait between scans.
  virtual void Stop() = 0;
  // A source that simulates the robot's world (sim://) gives the motors
  // that move the robot in it: what motors "sim" and "auto" drive. Real
  // sensors and recordings have none.
  virtual std::unique_ptr<motors::MotorInterface> SimulatedMotors() { return nullptr; }
};

}  // namespace legd
