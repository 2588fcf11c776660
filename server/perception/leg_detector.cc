#include "server/perception/leg_detector.h"

#include "server/perception/scan_segmenter.h"
#include "server/perception/shape_features.h"

namespace legd::perception {

std::vector<LegCandidate> DetectLegClusters(const LaserScan& scan,
                                            const v1::SegmentationConfig& segmentation,
                                            const LegClassifierInterface& classifier,
                                            double max_candidate_width_m) {
  return ClassifyClusters(SegmentScan(scan, segmentation), scan, classifier, max_candidate_width_m);
}

std::vector<LegCandidate> ClassifyClusters(std::vector<PointCluster> clusters,
                                           const LaserScan& scan,
                                           const LegClassifierInterface& classifier,
                                           double max_candidate_width_m) {
  std::vector<LegCandidate> out;
  out.reserve(clusters.size());
  const LegClassifierInterface::FeatureNeeds needs = classifier.feature_needs();
  for (auto& c : clusters) {
    LegCandidate cand;
    cand.features = ComputeOutlineFeatures(c);
    if (max_candidate_width_m <= 0 || cand.features.width_m <= max_candidate_width_m) {
      AddBasicFeatures(c, scan, &cand.features);
      if (needs.rich) AddRichFeatures(c, scan, &cand.features);
      if (needs.shape) AddShapeFeatures(c, scan, &cand.features);
      cand.score = classifier.Classify(cand.features);
    } else {
      cand.score.decision_value = -cand.features.width_m;  // ranks below every candidate
    }
    cand.cluster = std::move(c);
    out.push_back(std::move(cand));
  }
  return out;
}

}  // namespace legd::perception
