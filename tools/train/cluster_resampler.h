#pragma once

#include <optional>
#include <random>

#include "base/laser_scan.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/point_cluster.h"

namespace legd::train {

// Where another laser sees an object from, and how.
struct Viewpoint {
  double range_m = 2;                  // of the object's mean from the laser
  double angle_increment_rad = 0.006;  // the laser's beam spacing
  double range_noise_m = 0.01;         // Gaussian, standard deviation
  double phase = 0;                    // [0, 1): where the beams fall, in beam spacings
};

// An object as that laser sees it: a small scan holding the beams that hit
// it and one beam either side, and the cluster its segmentation makes of it.
struct ResampledCluster {
  LaserScan scan;
  perception::PointCluster cluster;
};

// Re-samples a labelled cluster as the laser at `view` would see it. The
// cluster's points, in beam order, are the object's outline as a polyline;
// it is turned so that its mean (cluster.mean_x/y, as UpdateMean leaves
// it) lies on the x axis (the features do not
// depend on the bearing), moved along that axis to view.range_m, and cut by
// the beams at (i + phase) * increment: each beam's nearest crossing, its
// range blurred with the noise. The beam before the first hit and after
// the last are set as in the original scan: farther away (1 m) where the
// original's neighbour was valid and farther, and no return otherwise (the
// occlusion features keep their value). The result is segmented with
// `segmentation` as the pipeline does; nothing when that gives other than
// one cluster (fewer than min_points hit, or a gap the segmentation splits
// at), when the cluster has fewer than two points to make an outline, or
// for a view without a positive range and increment or with negative noise.
std::optional<ResampledCluster> ResampleCluster(const perception::PointCluster& cluster,
                                                bool free_before, bool free_after,
                                                const Viewpoint& view,
                                                const v1::SegmentationConfig& segmentation,
                                                std::mt19937_64* rng);

}  // namespace legd::train
