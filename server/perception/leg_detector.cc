#include "server/perception/leg_detector.h"

#include "server/perception/scan_segmenter.h"

namespace legd::perception {

std::vector<LegCandidate> DetectLegClusters(const LaserScan& scan,
                                            const v1::SegmentationConfig& segmentation,
                                            const LegClassifierInterface& classifier) {
  std::vector<PointCluster> clusters = SegmentScan(scan, segmentation);
  std::vector<LegCandidate> out;
  out.reserve(clusters.size());
  for (auto& c : clusters) {
    LegCandidate cand;
    cand.features = ComputeFeatures(c, scan);
    cand.score = classifier.Classify(cand.features);
    cand.cluster = std::move(c);
    out.push_back(std::move(cand));
  }
  return out;
}

}  // namespace legd::perception
