#include "sim/sim_session.h"

namespace legd::sim {

// The LiDAR's noise stream is seeded apart from the people's, so changing
// one scenario's people leaves the noise of the others alone.
SimSession::SimSession(const v1::Scenario& scenario, uint32_t seed)
    : world_(scenario, seed), lidar_(scenario.lidar(), seed ^ 0x9E3779B9u) {}

SimScan SimSession::Next() {
  if (!first_) world_.Advance(lidar_.scan_period_s());
  first_ = false;
  return lidar_.Scan(world_);
}

SimScan SimSession::ScanAt(double time_s, int samples) {
  world_.AdvanceTo(time_s);
  first_ = false;
  return lidar_.Scan(world_, samples);
}

}  // namespace legd::sim
