#pragma once

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace legd::motors {

// A differential drive's two wheels, by linear rim speed. Backends: the
// simulated robot (sim), none, and - behind this same interface - serial
// motor controllers (RoboClaw packet serial; ODrive ASCII later). Called
// from the motion loop only.
class MotorInterface {
 public:
  virtual ~MotorInterface() = default;
  // Commands both wheels at once. An error is a driver fault: the motion
  // loop stops commanding motion and reports it.
  virtual absl::Status SetWheelSpeeds(double left_mps, double right_mps) = 0;
  // One line for status ("sim", "none", "roboclaw /dev/ttyACM0 ...").
  virtual std::string Describe() const = 0;
  // Distance each wheel has rolled since start (encoders), metres;
  // UNIMPLEMENTED where the backend has no encoders to read.
  struct WheelTravel {
    double left_m = 0, right_m = 0;
  };
  virtual absl::StatusOr<WheelTravel> ReadWheelTravel() {
    return absl::UnimplementedError("no wheel encoders");
  }
  // An emergency stop, from any thread: a command in progress that is not
  // a stop is abandoned (no more tries; what it had not yet sent is
  // discarded) and returns CANCELLED, as does every non-zero command after
  // it, until a zero has been written. So nothing computed before the stop
  // can reach the wire after the stop's zero, however long the port takes.
  // Backends whose commands cannot be in progress need do nothing.
  virtual void Preempt() {}
  // The motion loop's answer to "how much longer may the wheels move on
  // the command just given?" (its data's freshness left on the monotonic
  // clock; zero or less once stale or with a stop waiting). A backend that
  // retries a command asks before each try and starts it only if the data
  // stays fresh until the try has reached the device (for a retry, until
  // its answer is due too): a motion command past it is given up, never
  // re-sent on data gone stale (ABORTED: not a fault; an earlier try may
  // have gone out). Reads that can wait may ask too and give way (ABORTED);
  // a backend documents which do. Set once, before the first
  // command; asked from the motion loop's thread only. Backends whose
  // commands cannot be in progress need do nothing.
  using MotionGate = std::function<absl::Duration()>;
  virtual void SetMotionGate(MotionGate) {}
};

// No motors: commands are accepted and go nowhere (perception-only robots,
// bag replay).
class NoMotors final : public MotorInterface {
 public:
  absl::Status SetWheelSpeeds(double, double) override { return absl::OkStatus(); }
  std::string Describe() const override { return "none"; }
};

}  // namespace legd::motors
