#include "server/pipeline/perception_pipeline.h"

#include <algorithm>
#include <chrono>

#include "server/perception/scan_decimation.h"
#include "server/perception/scan_segmenter.h"
#include "server/perception/shadow_filter.h"

namespace legd::pipeline {

PerceptionPipeline::PerceptionPipeline(
    const v1::PerceptionConfig& perception, const v1::TrackerConfig& tracker,
    std::unique_ptr<perception::LegClassifierInterface> classifier)
    : perception_(perception), classifier_(std::move(classifier)), tracker_(tracker) {}

PipelineOutput PerceptionPipeline::Process(const LaserScan& scan,
                                           const std::optional<Rigid2>& pose) {
  using Clock = std::chrono::steady_clock;
  PipelineOutput out;
  const auto t0 = Clock::now();
  const double increment = perception_.detection_angle_increment_rad() > 0
                               ? perception_.detection_angle_increment_rad()
                               : classifier_->detection_angle_increment_rad();
  const int stride = perception::DetectionStride(scan, increment);
  // A copy only when detection sees something other than the scan itself.
  const bool own = stride > 1 || perception_.shadow_filter().enabled();
  LaserScan changed;
  if (own) {
    changed = stride > 1 ? perception::DecimateScan(scan, stride) : scan;
    perception::RemoveShadowPoints(perception_.shadow_filter(), &changed);
  }
  const LaserScan& detect_scan = own ? changed : scan;
  auto segments = perception::SegmentScan(detect_scan, perception_.segmentation());
  const auto ts = Clock::now();
  out.clusters = perception::ClassifyClusters(std::move(segments), detect_scan, *classifier_,
                                              perception_.classifier().max_candidate_width_m());
  if (stride > 1) {
    // Back to the full scan's beams.
    for (auto& c : out.clusters) {
      for (auto& p : c.cluster.points) p.beam *= stride;
    }
  }
  const auto t1 = Clock::now();
  std::vector<tracking::LegDetection> dets;
  dets.reserve(out.clusters.size());
  const int last_beam = static_cast<int>(scan.ranges_m.size()) - 1;
  for (const auto& c : out.clusters) {
    tracking::LegDetection d{
        c.cluster.mean_x, c.cluster.mean_y, c.score.score, {}, c.features.width_m};
    if (stride > 1 && !c.cluster.points.empty()) {
      // Every beam the cluster spans belongs to it, not only those detection saw.
      const int from = c.cluster.points.front().beam,
                to = std::min(c.cluster.points.back().beam + stride - 1, last_beam);
      for (int b = std::min(from, to); b <= std::max(from, to); ++b) d.beams.push_back(b);
    } else {
      d.beams.reserve(c.cluster.points.size());
      for (const auto& p : c.cluster.points) d.beams.push_back(p.beam);
    }
    dets.push_back(std::move(d));
  }
  out.people = tracker_.Update(scan.acquisition_time, scan, dets, pose);
  const auto t2 = Clock::now();
  out.times.segment_s = std::chrono::duration<double>(ts - t0).count();
  out.times.classify_s = std::chrono::duration<double>(t1 - ts).count();
  out.times.detect_s = out.times.segment_s + out.times.classify_s;
  out.times.track_s = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

}  // namespace legd::pipeline
