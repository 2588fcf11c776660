#pragma once

#include <cstdint>

#include "base/laser_scan.h"

namespace legd::bench {

// A seeded synthetic 360-degree scan for benchmarks: a 14 x 10 m room, 10
// people (two 6 cm legs each) and 30 clutter objects (chair and table legs,
// posts, boxes as circles of 1.5-20 cm) at 0.8-6 m, ray-cast exactly with
// nearest-hit occlusion and 1 cm range noise.
LaserScan SyntheticR2000Scan(int samples_per_scan, uint64_t seed);

}  // namespace legd::bench
