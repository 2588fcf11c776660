#include "tools/train/self_labeller.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "absl/strings/str_cat.h"
#include "server/perception/scan_segmenter.h"
#include "server/perception/shadow_filter.h"
#include "server/pipeline/perception_pipeline.h"
#include "tools/train/recording_map.h"

namespace legd::train {
namespace {

Rigid2 PoseOf(const ScanFrame& f) { return f.sensor_pose.value_or(Rigid2{}); }

// The reported people of one scan, in the fixed frame and the sensor's.
struct SeenPerson {
  uint64_t id = 0;
  bool seen = false;  // its legs seen in this scan: not coasting, not behind an occluder
  double x = 0, y = 0, sensor_x = 0, sensor_y = 0;
};

struct Walk {
  double first_s = 0, last_s = 0;
  double start_x = 0, start_y = 0, travel_m = 0;
  int positions = 0, on_free = 0;
};

double Width(const perception::PointCluster& c) {
  return std::hypot(c.points.back().x - c.points.front().x, c.points.back().y - c.points.front().y);
}

bool NearTruth(const ScanFrame& f, double x, double y, double radius) {
  for (const auto& g : f.ground_truth) {
    if (std::hypot(g.x - x, g.y - y) <= radius) return true;
  }
  return false;
}

class Labeller {
 public:
  Labeller(const std::vector<ScanFrame>& frames, const v1::PerceptionConfig& perception,
           const SelfLabelOptions& options)
      : frames_(frames),
        perception_(perception),
        o_(options),
        map_(options.map_resolution_m, options.max_range_m) {}

  // Pass 1: the tracker's people and the whole recording's map.
  void Track(pipeline::PerceptionPipeline& pipeline) {
    people_.resize(frames_.size());
    for (size_t k = 0; k < frames_.size(); ++k) {
      const ScanFrame& f = frames_[k];
      const pipeline::PipelineOutput out = pipeline.Process(f.scan, f.sensor_pose);
      if (o_.fixed_frame) map_.Add(f.scan, PoseOf(f));
      const double t =
          absl::ToDoubleSeconds(f.scan.acquisition_time - frames_.front().scan.acquisition_time);
      for (const auto& p : out.people) {
        people_[k].push_back({p.id, p.state == tracking::PersonState::kConfirmed && p.updated, p.x,
                              p.y, p.sensor_x, p.sensor_y});
        auto [it, fresh] = walks_.try_emplace(p.id);
        Walk& w = it->second;
        if (fresh) {
          w.first_s = t;
          w.start_x = p.x;
          w.start_y = p.y;
        }
        w.last_s = t;
        w.travel_m = std::max(w.travel_m, std::hypot(p.x - w.start_x, p.y - w.start_y));
      }
    }
    const double span_s = frames_.size() > 1
                              ? absl::ToDoubleSeconds(frames_.back().scan.acquisition_time -
                                                      frames_.front().scan.acquisition_time)
                              : 0;
    const double rate = span_s > 0 ? (frames_.size() - 1) / span_s : 10;
    min_static_hits_ = std::max(3.0, o_.min_static_s * rate);
    // Where the walkers stood, now that the map has seen everything.
    for (const auto& scan_people : people_) {
      for (const auto& p : scan_people) {
        Walk& w = walks_[p.id];
        ++w.positions;
        const auto c = map_.At(p.x, p.y);
        w.on_free += c.passes > c.hits;
      }
    }
  }

  bool IsWalker(uint64_t id) const {
    const Walk& w = walks_.at(id);
    if (!o_.fixed_frame) return w.last_s - w.first_s >= o_.min_unplaced_track_s;
    return w.last_s - w.first_s >= o_.min_track_s && w.travel_m >= o_.min_travel_m &&
           w.on_free >= o_.min_free_share * w.positions;
  }

  bool IsStatic(const perception::PointCluster& c, const Rigid2& pose) const {
    if (!o_.fixed_frame) return false;  // nothing is known to stay put
    int fixed = 0;
    for (const auto& p : c.points) {
      double x = 0, y = 0;
      pose.Apply(p.x, p.y, &x, &y);
      const auto n = map_.At(x, y);
      fixed += n.hits >= min_static_hits_ && n.hits >= o_.min_static_share * (n.hits + n.passes);
    }
    return fixed >= o_.min_static_points * static_cast<double>(c.points.size());
  }

  // Pass 2: label the clusters of every scan.
  void Label(SelfLabels* out) {
    auto& st = out->stats;
    st.scans = static_cast<int>(frames_.size());
    st.people = static_cast<int>(walks_.size());
    for (const auto& [id, w] : walks_) st.walkers += IsWalker(id);
    const size_t first_held =
        static_cast<size_t>(std::ceil((1 - o_.holdout_share) * frames_.size()));
    for (size_t k = 0; k < frames_.size(); ++k) {
      const ScanFrame& f = frames_[k];
      st.annotated = st.annotated || f.annotated;
      LaserScan scan = f.scan;
      perception::RemoveShadowPoints(perception_.shadow_filter(), &scan);
      const auto clusters = perception::SegmentScan(scan, perception_.segmentation());
      std::vector<int> label(clusters.size(), -1);  // -1 none, 0 clutter, 1 leg
      LabelLegs(k, clusters, &label);
      LabelClutter(k, clusters, &label);
      const bool held = k >= first_held;
      for (size_t i = 0; i < clusters.size(); ++i) {
        if (label[i] < 0) continue;
        // Not the points: --adapt reads only the features, and a long
        // recording's walls would hold hundreds of points each, every scan.
        LabelledCluster c =
            DescribeCluster(clusters[i], scan, label[i] == 1, o_.group, /*with_points=*/false);
        const double mx = clusters[i].mean_x, my = clusters[i].mean_y;
        if (c.is_leg) {
          ++st.positives;
          st.positives_near_truth += f.annotated && NearTruth(f, mx, my, o_.leg_radius_m);
        } else {
          ++st.negatives;
          st.negatives_near_truth += f.annotated && NearTruth(f, mx, my, o_.person_clearance_m);
        }
        auto& to = c.is_leg ? (held ? out->held_out_positives : out->positives)
                            : (held ? out->held_out_negatives : out->negatives);
        to.push_back(std::move(c));
      }
    }
  }

 private:
  bool InRange(const perception::PointCluster& c) const {
    return std::hypot(c.mean_x, c.mean_y) <= o_.max_range_m;
  }

  // Each walker seen in scan k takes its nearest two clusters within reach
  // (a cluster goes to the nearest walker only).
  void LabelLegs(size_t k, const std::vector<perception::PointCluster>& clusters,
                 std::vector<int>* label) const {
    const Rigid2 pose = PoseOf(frames_[k]);
    std::vector<std::pair<double, size_t>> nearest_walker(clusters.size(),
                                                          {o_.leg_radius_m, SIZE_MAX});
    const auto& people = people_[k];
    for (size_t j = 0; j < people.size(); ++j) {
      if (!people[j].seen || !IsWalker(people[j].id)) continue;
      for (size_t i = 0; i < clusters.size(); ++i) {
        const double d = std::hypot(clusters[i].mean_x - people[j].sensor_x,
                                    clusters[i].mean_y - people[j].sensor_y);
        if (d <= nearest_walker[i].first) nearest_walker[i] = {d, j};
      }
    }
    for (size_t j = 0; j < people.size(); ++j) {
      std::vector<std::pair<double, size_t>> mine;
      for (size_t i = 0; i < clusters.size(); ++i) {
        if (nearest_walker[i].second == j && InRange(clusters[i]) &&
            Width(clusters[i]) <= o_.max_leg_width_m && !IsStatic(clusters[i], pose)) {
          mine.emplace_back(nearest_walker[i].first, i);
        }
      }
      std::sort(mine.begin(), mine.end());
      for (size_t m = 0; m < std::min<size_t>(2, mine.size()); ++m) (*label)[mine[m].second] = 1;
    }
  }

  void LabelClutter(size_t k, const std::vector<perception::PointCluster>& clusters,
                    std::vector<int>* label) const {
    const Rigid2 pose = PoseOf(frames_[k]);
    for (size_t i = 0; i < clusters.size(); ++i) {
      if ((*label)[i] >= 0 || !InRange(clusters[i]) ||
          (o_.fixed_frame && !IsStatic(clusters[i], pose)))
        continue;
      const double clearance = o_.fixed_frame ? o_.person_clearance_m : o_.unplaced_clearance_m;
      bool near_person = false;
      for (const auto& p : people_[k]) {
        near_person = near_person || std::hypot(clusters[i].mean_x - p.sensor_x,
                                                clusters[i].mean_y - p.sensor_y) <= clearance;
      }
      if (!near_person) (*label)[i] = 0;
    }
  }

  const std::vector<ScanFrame>& frames_;
  const v1::PerceptionConfig& perception_;
  const SelfLabelOptions o_;
  RecordingMap map_;
  std::vector<std::vector<SeenPerson>> people_;  // by scan
  std::map<uint64_t, Walk> walks_;               // by person id
  double min_static_hits_ = 3;
};

}  // namespace

absl::StatusOr<SelfLabels> SelfLabel(const std::vector<ScanFrame>& frames,
                                     const v1::PerceptionConfig& perception,
                                     const v1::TrackerConfig& tracker,
                                     std::unique_ptr<perception::LegClassifierInterface> classifier,
                                     const SelfLabelOptions& options) {
  if (frames.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("a recording of ", frames.size(), " scans labels nothing"));
  }
  if (!(options.holdout_share >= 0 && options.holdout_share < 1)) {
    return absl::InvalidArgumentError("holdout share must be in [0, 1)");
  }
  pipeline::PerceptionPipeline pipeline(perception, tracker, std::move(classifier));
  Labeller labeller(frames, perception, options);
  labeller.Track(pipeline);
  SelfLabels out;
  labeller.Label(&out);
  return out;
}

}  // namespace legd::train
