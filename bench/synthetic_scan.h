#pragma once

#include <cstdint>
#include <vector>

#include "base/laser_scan.h"

namespace legd::bench {

// A seeded synthetic 360-degree scan for benchmarks: a 14 x 10 m room, 10
// people (two 6 cm legs each) and 30 clutter objects (chair and table legs,
// posts, boxes as circles of 1.5-20 cm) at 0.8-6 m, ray-cast exactly with
// nearest-hit occlusion and 1 cm range noise.
LaserScan SyntheticR2000Scan(int samples_per_scan, uint64_t seed);

// A seeded sequence of such scans at 20 Hz with the people walking: `people`
// walkers (0.5-1.5 m/s, straight lines turning back at the walls, legs
// swinging at 1.8 steps/s) among `clutter` fixed objects, in the same room.
// Scan k is stamped k * 50 ms after the Unix epoch.
std::vector<LaserScan> SyntheticCrowdSequence(int samples_per_scan, int people, int clutter,
                                              int frames, uint64_t seed);

}  // namespace legd::bench
