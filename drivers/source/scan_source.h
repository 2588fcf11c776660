#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/scan_frame.h"
#include "drivers/motors/motor_interface.h"
#include "legd/v1/daemon.pb.h"

namespace legd::source {

// Where a client's scans enter legd (ingest://, fed by the
// Perception.PublishScans RPC).
class ScanIngestInterface {
 public:
  // One client's feed; closing it (destroying it) frees the door for the next.
  class Feed {
   public:
    virtual ~Feed() = default;
    // Runs `frame` through the daemon's per-scan work before it returns.
    // UNAVAILABLE once the source is stopping.
    virtual absl::Status Publish(const ScanFrame& frame) = 0;
  };
  virtual ~ScanIngestInterface() = default;
  // `feeder` names the client in status. FAILED_PRECONDITION while another
  // feed is open, UNAVAILABLE once the source is stopping.
  virtual absl::StatusOr<std::unique_ptr<Feed>> Open(const std::string& feeder) = 0;
};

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
  // A source fed by clients (ingest://) gives its door; the others none.
  virtual ScanIngestInterface* Ingest() { return nullptr; }
};

}  // namespace legd::source
