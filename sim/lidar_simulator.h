#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "base/laser_scan.h"
#include "base/scan_frame.h"
#include "legd/v1/scenario.pb.h"
#include "sim/world.h"

namespace legd::sim {

// One simulated scan and what was really there.
struct SimScan {
  double time_s = 0;
  Rigid2 robot;  // the sensor in the world frame
  std::vector<float>
      ranges_m;  // beam i at -π + i·2π/N, counter-clockwise; +inf: no echo within range
  std::vector<float> intensities;  // R2000-like amplitudes, 32..4095
  // People hit by at least min_ground_truth_points beams, in the sensor frame.
  std::vector<PersonPosition> ground_truth;
  // Beams that hit each person, by id (those hit by any).
  std::map<uint32_t, int> hits;
};

// A 2D LiDAR with the R2000's geometry (360°, samples and frequency from the
// LidarSpec) casting rays into the World, so occlusion arises by itself.
// Gaussian range noise, a maximum range, and optional mixed pixels: at a
// depth edge a beam may return a blend of the two surfaces, as real
// scanners do. The scan is a snapshot of one instant.
class LidarSimulator {
 public:
  LidarSimulator(const v1::LidarSpec& spec, uint32_t seed);

  // `samples` 0: the spec's samples_per_scan. `mount`: the LiDAR's pose on
  // the robot's base.
  SimScan Scan(const World& world, int samples = 0, const Rigid2& mount = {});

  int samples_per_scan() const { return spec_.samples_per_scan(); }
  double scan_period_s() const { return 1.0 / spec_.scan_frequency_hz(); }

 private:
  const v1::LidarSpec spec_;
  std::mt19937 rng_;
};

// The scan as the perception pipeline takes it.
LaserScan ToLaserScan(const SimScan& scan, uint64_t sequence, double max_range_m);

}  // namespace legd::sim
