#pragma once

#include <vector>

#include "base/laser_scan.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/cluster_features.h"
#include "server/perception/leg_classifier_interface.h"
#include "server/perception/point_cluster.h"

namespace legd::perception {

struct LegCandidate {
  PointCluster cluster;
  ClusterFeatures features;
  LegScore score;
};

// One scan in, classified clusters out: segment -> features -> classify.
// Clusters wider than max_candidate_width_m (0 = no limit) get only the
// outline features (points, girth, width) and score 0. Pure; the classifier is borrowed.
std::vector<LegCandidate> DetectLegClusters(const LaserScan& scan,
                                            const v1::SegmentationConfig& segmentation,
                                            const LegClassifierInterface& classifier,
                                            double max_candidate_width_m);

// The second half of DetectLegClusters: features and classification of
// clusters already segmented from `scan`.
std::vector<LegCandidate> ClassifyClusters(std::vector<PointCluster> clusters,
                                           const LaserScan& scan,
                                           const LegClassifierInterface& classifier,
                                           double max_candidate_width_m);

}  // namespace legd::perception
