#include "server/perception/leg_detector.h"

#include <cmath>

#include "server/perception/scan_segmenter.h"

namespace legd::perception {
namespace {

// The width feature alone (first to last point, the same arithmetic as
// ComputeOutlineFeatures), to gate on before computing any other.
double Width(const PointCluster& c) {
  if (c.points.empty()) return 0;
  const double dx = c.points.back().x - c.points.front().x, dy = c.points.back().y - c.points.front().y;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

std::vector<LegCandidate> DetectLegClusters(const LaserScan& scan,
                                            const v1::SegmentationConfig& segmentation,
                                            const LegClassifierInterface& classifier,
                                            double max_candidate_width_m) {
  return ClassifyClusters(SegmentScan(scan, segmentation), scan, classifier, max_candidate_width_m);
}

std::vector<LegCandidate> ClassifyClusters(std::vector<PointCluster> clusters, const LaserScan& scan,
                                           const LegClassifierInterface& classifier,
                                           double max_candidate_width_m) {
  std::vector<LegCandidate> out;
  out.reserve(clusters.size());
  for (auto& c : clusters) {
    LegCandidate cand;
    if (max_candidate_width_m <= 0 || Width(c) <= max_candidate_width_m) {
      cand.features = ComputeBasicFeatures(c, scan);
      CompleteFeatures(c, scan, &cand.features);
      cand.score = classifier.Classify(cand.features);
    } else {
      cand.features = ComputeOutlineFeatures(c);
      cand.score.decision_value = -cand.features.width_m;  // ranks below every candidate
    }
    cand.cluster = std::move(c);
    out.push_back(std::move(cand));
  }
  return out;
}

}  // namespace legd::perception
