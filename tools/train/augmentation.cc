#include "tools/train/augmentation.h"

#include <cmath>
#include <random>

#include "server/perception/cluster_features.h"
#include "tools/train/cluster_resampler.h"

namespace legd::train {

std::vector<LabelledCluster> Augment(const std::vector<LabelledCluster>& clusters,
                                     const AugmentOptions& o,
                                     const v1::SegmentationConfig& segmentation,
                                     AugmentStats* stats) {
  *stats = {};
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> range(o.min_range_m, o.max_range_m);
  std::uniform_real_distribution<double> log_increment(std::log(o.min_increment_deg),
                                                       std::log(o.max_increment_deg));
  std::uniform_real_distribution<double> noise(o.min_noise_m, o.max_noise_m);
  std::uniform_real_distribution<double> phase(0.0, 1.0);
  constexpr double kRadPerDeg = 3.141592653589793 / 180.0;
  std::vector<LabelledCluster> out;
  out.reserve(clusters.size() * static_cast<size_t>(std::max(o.copies, 0)));
  for (const auto& c : clusters) {
    for (int i = 0; i < o.copies; ++i) {
      Viewpoint view;
      view.range_m = range(rng);
      view.angle_increment_rad = std::exp(log_increment(rng)) * kRadPerDeg;
      view.range_noise_m = noise(rng);
      view.phase = phase(rng);
      ++stats->drawn;
      if (o.sparser_only) {
        // As sparse as the recording at least: no nearer than the range at
        // which this increment gives the original's spacing.
        const double original = c.range_m * std::abs(c.angle_increment_rad);
        view.range_m = std::max(view.range_m, original / view.angle_increment_rad);
        if (view.range_m > o.max_range_m) continue;
      }
      const auto r = ResampleCluster(c.cluster, c.features.occluded_right == 0,
                                     c.features.occluded_left == 0, view, segmentation, &rng);
      if (!r) continue;
      ++stats->kept;
      LabelledCluster a;
      a.features = perception::ComputeFeatures(r->cluster, r->scan);
      a.is_leg = c.is_leg;
      a.group = c.group;
      a.range_m = view.range_m;
      a.angle_increment_rad = view.angle_increment_rad;
      // The points are not kept: a copy is not re-sampled again.
      out.push_back(std::move(a));
    }
  }
  return out;
}

}  // namespace legd::train
