#include "server/pipeline/perception_pipeline.h"

#include <chrono>

namespace legd {

PerceptionPipeline::PerceptionPipeline(const v1::PerceptionConfig& perception,
                                       const v1::TrackerConfig& tracker,
                                       std::unique_ptr<perception::LegClassifierInterface> classifier)
    : perception_(perception), classifier_(std::move(classifier)), tracker_(tracker) {}

PipelineOutput PerceptionPipeline::Process(const perception::LaserScan& scan,
                                           const std::optional<tracking::SensorPose>& pose) {
  using Clock = std::chrono::steady_clock;
  PipelineOutput out;
  const auto t0 = Clock::now();
  out.clusters = perception::DetectLegClusters(scan, perception_.segmentation(), *classifier_,
                                               perception_.classifier().max_candidate_width_m());
  const auto t1 = Clock::now();
  std::vector<tracking::LegDetection> dets;
  dets.reserve(out.clusters.size());
  for (const auto& c : out.clusters) {
    tracking::LegDetection d{c.cluster.mean_x, c.cluster.mean_y, c.score.score, {}};
    d.beams.reserve(c.cluster.points.size());
    for (const auto& p : c.cluster.points) d.beams.push_back(p.beam);
    dets.push_back(std::move(d));
  }
  out.people = tracker_.Update(scan.acquisition_time, scan, dets, pose);
  const auto t2 = Clock::now();
  out.times.detect_s = std::chrono::duration<double>(t1 - t0).count();
  out.times.track_s = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

}  // namespace legd
