#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "base/mutex.h"
#include "drivers/r2000/emulator/scan_scene.h"
#include "sim/sim_session.h"

namespace legd::sim {

// The simulated world as the R2000 emulator's scene: each Render advances
// the world to the emulator's clock and ray-casts it, and files the ground
// truth and robot pose under the scan number, where the source that
// receives the scan through the real driver looks them up.
class SimScene final : public r2000::ScanSceneInterface {
 public:
  struct Truth {
    std::vector<PersonPosition> people;  // sensor frame
    Rigid2 robot;                                // world frame
  };

  SimScene(const v1::Scenario& scenario, uint32_t seed);

  void Render(double time_s, uint16_t scan_number, int samples, std::vector<float>* ranges_m,
              std::vector<float>* amplitudes) override;

  // The truth of a recent scan (the last 256 are kept).
  std::optional<Truth> TruthFor(uint16_t scan_number) const;
  // What the motors command (the robot integrates it between scans).
  void SetWheelSpeeds(double left_mps, double right_mps);

 private:
  struct Entry {
    bool valid = false;
    uint16_t scan_number = 0;
    Truth truth;
  };
  mutable legd::Mutex mu_;
  SimSession session_ ABSL_GUARDED_BY(mu_);
  std::array<Entry, 256> recent_ ABSL_GUARDED_BY(mu_);
};

}  // namespace legd::sim
