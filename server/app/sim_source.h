#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "server/app/r2000_source.h"
#include "sim/sim_scene.h"
#include "sim/sim_uri.h"

namespace legd {

// The built-in simulation (sim://SCENARIO?seed=N), the default source: the
// scenario's world is the scene of an in-process R2000 emulator on
// loopback, and the real R2000 driver streams from it, so the simulated
// scans take the same path as a sensor's (HTTP commands, TCP packets,
// framing, assembly). Each frame gets the simulation's ground truth and
// robot pose for its scan number, so the online MOT counters fill.
class SimSource final : public ScanSourceInterface {
 public:
  // `clock` must outlive the source.
  static absl::StatusOr<std::unique_ptr<SimSource>> Create(const sim::SimUri& uri, const Clock* clock,
                                                           metrics::Registry* metrics,
                                                           FrameCallback on_frame,
                                                           StateCallback on_state);
  ~SimSource() override { Stop(); }

  void Start() override { source_->Start(); }
  void Stop() override { source_->Stop(); }

  // For the simulated motors: the robot follows these wheel speeds.
  const std::shared_ptr<sim::SimScene>& scene() { return scene_; }
  uint16_t emulator_port() const { return emulator_->http_port(); }

 private:
  SimSource() = default;
  std::shared_ptr<sim::SimScene> scene_;
  std::unique_ptr<r2000::R2000Emulator> emulator_;
  std::unique_ptr<R2000Source> source_;  // last: stops before the emulator goes
};

}  // namespace legd
