#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "base/mutex.h"
#include "base/rigid2.h"
#include "drivers/r2000/emulator/scan_scene.h"
#include "sim/lidar_simulator.h"
#include "sim/shared_world.h"

namespace legd::sim {

// The simulated world as one emulated LiDAR's scene: each Render advances
// the world to the emulator's clock and ray-casts it from the sensor's
// mounting pose on the robot, and files the ground truth and the sensor's
// pose under the scan number, where the source that receives the scan
// through the real driver looks them up. Several scenes may share one
// world (a robot with a front and a back LiDAR).
class SimScene final : public r2000::ScanSceneInterface {
 public:
  struct Truth {
    // Everyone some LiDAR of the world sees, in this sensor's frame.
    std::vector<PersonPosition> people;
    Rigid2 sensor;  // world frame
  };

  // A world of its own, the LiDAR at the base origin.
  SimScene(const v1::Scenario& scenario, uint32_t seed);
  // One more LiDAR in `world`, at `mount` on the robot's base.
  SimScene(std::shared_ptr<SharedWorld> world, const v1::LidarSpec& lidar, const Rigid2& mount);

  void Render(double time_s, uint16_t scan_number, int samples, std::vector<float>* ranges_m,
              std::vector<float>* amplitudes) override;

  // The truth of a recent scan (the last 256 are kept).
  std::optional<Truth> TruthFor(uint16_t scan_number) const;
  // What the motors command (the robot integrates it between scans).
  void SetWheelSpeeds(double left_mps, double right_mps);

  const std::shared_ptr<SharedWorld>& world() const { return world_; }

 private:
  struct Entry {
    bool valid = false;
    uint16_t scan_number = 0;
    Truth truth;
  };
  const std::shared_ptr<SharedWorld> world_;
  const int view_;
  const Rigid2 mount_;
  const int min_truth_points_;
  mutable legd::Mutex mu_;  // after the world's, never before
  LidarSimulator lidar_ ABSL_GUARDED_BY(mu_);
  std::array<Entry, 256> recent_ ABSL_GUARDED_BY(mu_);
};

}  // namespace legd::sim
