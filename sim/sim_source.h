#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "drivers/r2000/r2000_source.h"
#include "drivers/source/source_registry.h"
#include "sim/sim_scene.h"
#include "sim/sim_uri.h"

namespace legd::sim {

// The built-in simulation (sim://SCENARIO?seed=N), the default source: the
// scenario's world, seen from the sensor's mounting pose, is the scene of an in-process R2000
// emulator on loopback, and the real R2000 driver streams from it, so the simulated scans take the
// same path as a sensor's (HTTP commands, TCP packets, framing, assembly). Each frame gets the
// simulation's ground truth and robot pose for its scan number, so the online MOT counters fill.
class SimSource final : public source::ScanSourceInterface {
 public:
  // UNAVAILABLE when the emulator cannot listen on loopback.
  static absl::StatusOr<std::unique_ptr<SimSource>> Create(const SimUri& uri,
                                                           source::SourceContext context);
  ~SimSource() override { Stop(); }

  void Start() override { source_->Start(); }
  void Stop() override { source_->Stop(); }
  // Wheels that move the simulated robot.
  std::unique_ptr<motors::MotorInterface> SimulatedMotors() override;

  uint16_t emulator_port() const { return emulator_->http_port(); }

 private:
  SimSource() = default;
  std::shared_ptr<SimScene> scene_;
  std::unique_ptr<r2000::R2000Emulator> emulator_;
  std::unique_ptr<r2000::R2000Source> source_;  // last: stops before the emulator goes
};

// sim://SCENARIO[?seed=N], its LiDAR at the configured mounting pose. The
// simulated LiDARs of a robot with several (source.sensors) scan one world.
absl::Status RegisterSimSource(source::SourceRegistry* registry);

}  // namespace legd::sim
