#pragma once

#include "base/laser_scan.h"
#include "server/perception/cluster_features.h"
#include "server/perception/point_cluster.h"

namespace legd::perception {

// The spacing the shape features see between points, whatever the laser:
// a cluster sampled more finely than this at its range is averaged down to
// it first, runs of k consecutive points to one, k the nearest integer to
// kShapeSpacingM / (range * |angle increment|). A leg 12 cm across is then
// about six points at 0.1° and 1 m as at 0.35° and 2.5 m, and averaging
// takes the range noise of fine beams down with it; coarser clusters are
// used as they are.
inline constexpr double kShapeSpacingM = 0.02;

// Fills the shape_* fields of `features` and the occlusion flags
// (FeatureSet::kShape): means and
// root-mean-squares over the averaged points rather than sums, so that they
// do not grow with the number of beams that hit the object. `features` must
// hold ComputeBasicFeatures of the same cluster and scan (the distance is
// the averaging's range). Every value is finite; a cluster of one or two
// averaged points has its documented fallbacks (docs/algorithm.md).
void AddShapeFeatures(const PointCluster& cluster, const LaserScan& scan,
                      ClusterFeatures* features);

}  // namespace legd::perception
