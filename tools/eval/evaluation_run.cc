#include "tools/eval/evaluation_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "server/perception/leg_detector.h"
#include "server/tracking/people_tracker.h"

namespace legd::eval {

absl::StatusOr<EvalProtocol> ProtocolFor(const AnnotatedDataset& ds, const std::string& name) {
  EvalProtocol p;
  p.name = name;
  if (name == "leigh2015") {
    p.conventions = evaluation::MotConventions::Leigh2015();
  } else if (name == "pymotmetrics") {
    p.conventions = evaluation::MotConventions::PyMotMetrics(0.75);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown protocol '", name, "' (want leigh2015 or pymotmetrics)"));
  }
  if (absl::StrContains(ds.path, "general_tracking")) {
    constexpr double kDeg = M_PI / 180.0;
    p.conventions.bearing_window_rad = std::make_pair(-80 * kDeg, 12 * kDeg);
  }
  p.ignore_false_positives = absl::StrContains(ds.path, "following");
  return p;
}

absl::StatusOr<EvalResult> Evaluate(const AnnotatedDataset& ds,
                                    const perception::LegClassifierInterface& classifier,
                                    const v1::PerceptionConfig& perception,
                                    const v1::TrackerConfig& tracker_config,
                                    const EvalProtocol& protocol, int first, int count,
                                    std::ostream* trace) {
  const int n = static_cast<int>(ds.frames.size());
  if (first < 0 || first >= n) {
    return absl::OutOfRangeError(absl::StrCat("first frame ", first, " outside 0..", n - 1));
  }
  const int last = count > 0 ? std::min(n, first + count) : n;
  tracking::PeopleTracker tracker(tracker_config);
  evaluation::ClearMotAccumulator acc(protocol.conventions);
  std::vector<double> ms;
  for (int k = first; k < last; ++k) {
    const AnnotatedFrame& f = ds.frames[k];
    const auto t0 = std::chrono::steady_clock::now();
    const auto cands = perception::DetectLegClusters(f.scan, perception.segmentation(), classifier,
                                                     perception.classifier().max_candidate_width_m());
    std::vector<tracking::LegDetection> dets;
    dets.reserve(cands.size());
    for (const auto& c : cands) {
      tracking::LegDetection d{c.cluster.mean_x, c.cluster.mean_y, c.score.score, {}};
      for (const auto& p : c.cluster.points) d.beams.push_back(p.beam);
      dets.push_back(std::move(d));
    }
    const auto people = tracker.Update(f.scan.acquisition_time, f.scan, dets, f.sensor_pose);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    std::vector<evaluation::MotObject> hyp;
    for (const auto& p : people) hyp.push_back({static_cast<int64_t>(p.id), p.sensor_x, p.sensor_y});
    acc.UpdatePositions(k, f.ground_truth, hyp);
    if (trace != nullptr && (!f.ground_truth.empty() || !hyp.empty())) {
      *trace << "frame " << k << " gt";
      for (const auto& g : f.ground_truth) {
        // The best leg score among clusters within 0.4 m: can the detector see this person?
        double best = -1;
        for (const auto& c : cands) {
          if (std::hypot(c.cluster.mean_x - g.x, c.cluster.mean_y - g.y) < 0.4) best = std::max(best, c.score.score);
        }
        *trace << " " << g.id << "@(" << g.x << "," << g.y << ")s" << best;
      }
      *trace << " | people";
      for (const auto& h : hyp) *trace << " " << h.id << "@(" << h.x << "," << h.y << ")";
      int legs = 0;
      for (const auto& c : cands) legs += c.score.is_leg;
      *trace << " | clusters " << cands.size() << " legs " << legs << "\n";
    }
  }
  EvalResult r;
  r.mot = acc.Summary();
  if (protocol.ignore_false_positives) r.mot.false_positives = 0;
  r.frames = last - first;
  if (!ms.empty()) {
    double sum = 0;
    for (double x : ms) sum += x;
    r.mean_ms_per_scan = sum / ms.size();
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    r.median_ms_per_scan = ms[ms.size() / 2];
  }
  return r;
}

}  // namespace legd::eval
