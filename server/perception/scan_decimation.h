#pragma once

#include "base/laser_scan.h"

namespace legd::perception {

// The leg classifiers were trained on scans of one angular resolution
// (leg_tracker's 0.35°); on much denser scans a leg has several times the
// points of any training example and is missed at close range (measured:
// docs/accuracy.md). So detection can run on every stride-th beam, the
// stride that brings the scan closest to the model's resolution.
//
// The stride for `scan` at `target_increment_rad` (0: none): the integer
// nearest target / |increment|, at least 1.
int DetectionStride(const LaserScan& scan, double target_increment_rad);

// Every stride-th beam from the first: ranges, intensities and beam time
// offsets; angle_increment_rad scaled by `stride`.
LaserScan DecimateScan(const LaserScan& scan, int stride);

}  // namespace legd::perception
