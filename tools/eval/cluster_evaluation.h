#pragma once

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/leg_classifier_interface.h"
#include "tools/train/cross_validation.h"

namespace legd::eval {

// Labelled cluster data as leg_tracker records it for training: positive
// bags with LaserScans on /training_scan, each after a PoseArray of its leg
// clusters' means on /leg_cluster_positions; negatives from people-free
// bags (or a topic of the positive bags) where every cluster is clutter.
struct ClusterData {
  std::vector<std::string> positive_bags;
  std::vector<std::string> negative_bags;    // empty: the positive bags
  std::vector<std::string> negative_topics;  // their LaserScan topics
  double match_radius_m = 0.1;  // a cluster is a labelled leg when its mean lies this near a label
  double max_range_m = 5.0;     // negatives farther than this are dropped
};

struct ClusterEvaluation {
  train::Evaluation scores;
  size_t positives = 0, negatives = 0;
  int scans = 0, labels = 0;  // of the positive bags
};

// Reads the clusters as detection segments them (`perception`'s filter and
// segmentation) and scores `classifier` on them. INVALID_ARGUMENT when no
// labelled leg or no negative cluster is found (naming the bags and topics);
// a bag that cannot be read is its reader's error. `progress` gets a line
// per bag read.
absl::StatusOr<ClusterEvaluation> EvaluateOnClusters(
    const ClusterData& data, const perception::LegClassifierInterface& classifier,
    const v1::PerceptionConfig& perception,
    const std::function<void(const std::string&)>& progress);

}  // namespace legd::eval
