#include "tools/eval/evaluation_run.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "server/pipeline/perception_pipeline.h"

namespace legd::eval {

absl::StatusOr<EvalResult> Evaluate(const bag::AnnotatedDataset& ds,
                                    std::unique_ptr<perception::LegClassifierInterface> classifier,
                                    const v1::PerceptionConfig& perception,
                                    const v1::TrackerConfig& tracker_config,
                                    const EvalProtocol& protocol, int first, int count,
                                    std::ostream* trace) {
  const int n = static_cast<int>(ds.frames.size());
  if (first < 0 || first >= n) {
    return absl::OutOfRangeError(absl::StrCat("first frame ", first, " outside 0..", n - 1));
  }
  const int last = count > 0 ? std::min(n, first + count) : n;
  pipeline::PerceptionPipeline pipeline(perception, tracker_config, std::move(classifier));
  evaluation::ClearMotAccumulator acc(protocol.conventions);
  std::vector<double> ms;
  for (int k = first; k < last; ++k) {
    const ScanFrame& f = ds.frames[k];
    const pipeline::PipelineOutput o = pipeline.Process(f.scan, f.sensor_pose);
    const auto& cands = o.clusters;
    const auto& people = o.people;
    ms.push_back(1000.0 * (o.times.detect_s + o.times.track_s));
    std::vector<PersonPosition> hyp;
    for (const auto& p : people)
      hyp.push_back({static_cast<int64_t>(p.id), p.sensor_x, p.sensor_y});
    acc.UpdatePositions(k, f.ground_truth, hyp);
    if (trace != nullptr && (!f.ground_truth.empty() || !hyp.empty())) {
      *trace << "frame " << k << " gt";
      for (const auto& g : f.ground_truth) {
        // The best leg score among clusters within 0.4 m: can the detector see this person?
        double best = -1;
        for (const auto& c : cands) {
          if (std::hypot(c.cluster.mean_x - g.x, c.cluster.mean_y - g.y) < 0.4)
            best = std::max(best, c.score.score);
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
  if (protocol.ignore_false_positives()) r.mot.false_positives = 0;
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
