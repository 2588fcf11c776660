#include "sim/sim_scene.h"

namespace legd::sim {

SimScene::SimScene(const v1::Scenario& scenario, uint32_t seed) : session_(scenario, seed) {}

void SimScene::Render(double time_s, uint16_t scan_number, int samples, std::vector<float>* ranges_m,
                      std::vector<float>* amplitudes) {
  legd::MutexLock l(&mu_);
  SimScan scan = session_.ScanAt(time_s, samples);
  *ranges_m = std::move(scan.ranges_m);
  *amplitudes = std::move(scan.intensities);
  Entry& e = recent_[scan_number % recent_.size()];
  e.valid = true;
  e.scan_number = scan_number;
  e.truth.people = std::move(scan.ground_truth);
  e.truth.robot = scan.robot;
}

std::optional<SimScene::Truth> SimScene::TruthFor(uint16_t scan_number) const {
  legd::MutexLock l(&mu_);
  const Entry& e = recent_[scan_number % recent_.size()];
  if (!e.valid || e.scan_number != scan_number) return std::nullopt;
  return e.truth;
}

void SimScene::SetWheelSpeeds(double left_mps, double right_mps) {
  legd::MutexLock l(&mu_);
  session_.world().SetWheelSpeeds(left_mps, right_mps);
}

}  // namespace legd::sim
