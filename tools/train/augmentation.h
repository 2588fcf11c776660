#pragma once

#include <cstdint>
#include <vector>

#include "legd/v1/perception.pb.h"
#include "tools/train/labelled_clusters.h"

namespace legd::train {

// How labelled clusters are re-sampled as other lasers at other ranges would
// see them (ResampleCluster), so that a model learns the object and not the
// laser that recorded it.
struct AugmentOptions {
  int copies = 3;  // re-sampled copies per cluster (fewer where a draw gives no cluster)
  // Range of the object's mean: uniform in [min, max].
  double min_range_m = 0.5;
  double max_range_m = 9;
  // Beam spacing: log-uniform in [min, max] (0.1° is an R2000 UHD at its
  // finest useful setting, 0.5° a low-cost laser).
  double min_increment_deg = 0.08;
  double max_increment_deg = 0.6;
  // Range noise added (the recording's own noise stays): uniform in [min, max].
  double min_noise_m = 0.005;
  double max_noise_m = 0.02;
  // Only views that sample the object more sparsely than its recording
  // (range x increment at least the original's): finer views are what the
  // shape features' averaging already makes alike (shape_features.h), and
  // they crowd the training set with copies of what it has.
  bool sparser_only = true;
  uint64_t seed = 1;
};

struct AugmentStats {
  int drawn = 0;  // re-samplings tried
  int kept = 0;   // that made one cluster
};

// The re-sampled copies of `clusters` (not the originals), each keeping its
// label and cross-validation group and with its features computed on the
// re-sampled scan; deterministic for a seed. Draws that the segmentation
// would not see as one cluster of at least its min_points are dropped.
std::vector<LabelledCluster> Augment(const std::vector<LabelledCluster>& clusters,
                                     const AugmentOptions& options,
                                     const v1::SegmentationConfig& segmentation,
                                     AugmentStats* stats);

}  // namespace legd::train
