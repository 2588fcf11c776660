#pragma once

#include <cstdint>

#include "legd/v1/scenario.pb.h"
#include "sim/lidar_simulator.h"
#include "sim/world.h"

namespace legd::sim {

// A scenario running in simulated time: each Next() advances the world by
// one scan period and scans it. Deterministic given the scenario and seed,
// and as fast as the CPU allows (legd-eval, bag export, tests).
class SimSession {
 public:
  SimSession(const v1::Scenario& scenario, uint32_t seed);

  SimScan Next();
  // Advances the world to `time_s` (never back) and scans it with `samples`
  // beams (0: the scenario's): for a clock that is not the scan period's,
  // such as the R2000 emulator's.
  SimScan ScanAt(double time_s, int samples);

  World& world() { return world_; }
  const v1::Scenario& scenario() const { return world_.scenario(); }
  double scan_period_s() const { return lidar_.scan_period_s(); }

 private:
  World world_;
  LidarSimulator lidar_;
  bool first_ = true;
};

}  // namespace legd::sim
