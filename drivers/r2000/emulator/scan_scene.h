#pragma once

#include <cstdint>
#include <vector>

namespace legd::r2000 {

// What the emulated sensor sees. Beam i of `samples` points at
// -180° + i·360°/samples counter-clockwise in the sensor frame; a range of
// NaN means no echo. The simulator's world implements this; StaticScene is
// the built-in fallback.
class ScanSceneInterface {
 public:
  virtual ~ScanSceneInterface() = default;
  // Called from the emulator's scan thread once per scan, `time_s` after the
  // emulator started; `scan_number` is the one the scan's packets carry, so
  // a scene can file what it rendered (ground truth) under it.
  virtual void Render(double time_s, uint16_t scan_number, int samples,
                      std::vector<float>* ranges_m, std::vector<float>* amplitudes) = 0;
};

// A 10 m x 8 m room, the sensor 3 m from one wall, a pillar and a standing
// person's two legs: enough structure to check a whole driver path.
class StaticScene final : public ScanSceneInterface {
 public:
  void Render(double time_s, uint16_t scan_number, int samples, std::vector<float>* ranges_m,
              std::vector<float>* amplitudes) override;
};

}  // namespace legd::r2000
