#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/cluster_features.h"
#include "server/perception/point_cluster.h"

namespace legd::train {

// One cluster with its features and where it came from.
struct LabelledCluster {
  perception::ClusterFeatures features;
  // The points, and the beam spacing of the scan they came from: what
  // augmentation re-samples as another laser would see the object. Empty
  // for self-labelled clusters (self_labeller.h), which are not re-sampled.
  perception::PointCluster cluster;
  double angle_increment_rad = 0;
  bool is_leg = false;
  int group = 0;  // cross-validation group: the positive bag, or the negative laser
  double range_m = 0;
};

// `cluster` of `scan` (filtered and segmented as detection does) with its
// label and features; `with_points`: it keeps its points, for re-sampling.
LabelledCluster DescribeCluster(const perception::PointCluster& cluster, const LaserScan& scan,
                                bool is_leg, int group, bool with_points = true);

struct PositiveBagStats {
  int scans = 0;
  int labels = 0;
  int matched = 0;  // labels with a cluster whose mean lies within the match radius
};

// Positives from a leg_tracker *_extracted bag: LaserScans on /training_scan,
// each preceded by a PoseArray on /leg_cluster_positions holding the means of
// its leg clusters. Filters every scan as detection does (the perception
// config's shadow filter), segments it with its segmentation and keeps each
// cluster whose mean lies within match_radius_m of a label (nearest label,
// each label used once).
absl::StatusOr<std::vector<LabelledCluster>> LoadPositiveBag(
    const std::string& path, int group, const v1::PerceptionConfig& perception_config,
    double match_radius_m, PositiveBagStats* stats);

// Negatives from a people-free bag, filtered and segmented the same way:
// every cluster on each of `topics` whose mean lies within max_range_m; the group is base_group +
// the topic's index, so negatives are held out by laser.
absl::StatusOr<std::vector<LabelledCluster>> LoadNegativeBag(
    const std::string& path, const std::vector<std::string>& topics, int base_group,
    const v1::PerceptionConfig& perception_config, double max_range_m);

}  // namespace legd::train
