#include "sim/sim_scene.h"

#include <cmath>

namespace legd::sim {

namespace {

// The LiDAR's noise stream is seeded apart from the people's (as in
// SimSession), and each further LiDAR of a world apart from the first.
uint32_t NoiseSeed(uint32_t world_seed, int view) {
  return (world_seed ^ 0x9E3779B9u) + static_cast<uint32_t>(view) * 0x85EBCA6Bu;
}

}  // namespace

SimScene::SimScene(const v1::Scenario& scenario, uint32_t seed)
    : SimScene(std::make_shared<SharedWorld>(scenario, seed), scenario.lidar(), Rigid2{}) {}

SimScene::SimScene(std::shared_ptr<SharedWorld> world, const v1::LidarSpec& lidar,
                   const Rigid2& mount)
    : world_(std::move(world)),
      view_(world_->AddView()),
      mount_(mount),
      min_truth_points_(lidar.min_ground_truth_points()),
      lidar_(lidar, NoiseSeed(world_->seed(), view_)) {}

void SimScene::Render(double time_s, uint16_t scan_number, int samples,
                      std::vector<float>* ranges_m, std::vector<float>* amplitudes) {
  legd::MutexLock w(&world_->mu());
  World& world = world_->world();
  world.AdvanceTo(time_s);
  legd::MutexLock l(&mu_);
  SimScan scan = lidar_.Scan(world, samples, mount_);
  world_->SetHits(view_, std::move(scan.hits));
  *ranges_m = std::move(scan.ranges_m);
  *amplitudes = std::move(scan.intensities);
  Entry& e = recent_[scan_number % recent_.size()];
  e.valid = true;
  e.scan_number = scan_number;
  e.truth.sensor = scan.robot;
  e.truth.people.clear();
  const Rigid2 to_sensor = scan.robot.Inverse();
  for (const Walker& p : world.people()) {
    if (world_->MostHits(p.id()) < min_truth_points_) continue;
    double x, y;
    to_sensor.Apply(p.position().x, p.position().y, &x, &y);
    e.truth.people.push_back({static_cast<int64_t>(p.id()), x, y});
  }
}

std::optional<SimScene::Truth> SimScene::TruthFor(uint16_t scan_number) const {
  legd::MutexLock l(&mu_);
  const Entry& e = recent_[scan_number % recent_.size()];
  if (!e.valid || e.scan_number != scan_number) return std::nullopt;
  return e.truth;
}

void SimScene::SetWheelSpeeds(double left_mps, double right_mps) {
  legd::MutexLock w(&world_->mu());
  world_->world().SetWheelSpeeds(left_mps, right_mps);
}

}  // namespace legd::sim
