#include "tools/train/labelled_clusters.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/bag/bag_reader.h"
#include "server/perception/scan_segmenter.h"
#include "server/perception/shadow_filter.h"

namespace legd::train {

LabelledCluster DescribeCluster(const perception::PointCluster& cluster, const LaserScan& scan,
                                bool is_leg, int group, bool with_points) {
  LabelledCluster c;
  c.features = perception::ComputeFeatures(cluster, scan);
  c.is_leg = is_leg;
  c.group = group;
  c.range_m = std::hypot(cluster.mean_x, cluster.mean_y);
  if (with_points) c.cluster = cluster;
  c.angle_increment_rad = scan.angle_increment_rad;
  return c;
}

absl::StatusOr<std::vector<LabelledCluster>> LoadPositiveBag(
    const std::string& path, int group, const v1::PerceptionConfig& perception_config,
    double match_radius_m, PositiveBagStats* stats) {
  std::vector<LabelledCluster> out;
  std::vector<bag::Position2d> labels;
  bool have_labels = false;
  *stats = {};
  bag::BagVisitor v;
  v.on_pose_array = [&](const std::string&, absl::Time, const std::vector<bag::Position2d>& p) {
    labels = p;
    have_labels = true;
  };
  v.on_scan = [&](const std::string&, absl::Time, const std::string&, LaserScan scan) {
    ++stats->scans;
    if (!have_labels) return;  // a scan without its label array has no ground truth
    have_labels = false;
    stats->labels += static_cast<int>(labels.size());
    perception::RemoveShadowPoints(perception_config.shadow_filter(), &scan);
    auto clusters = perception::SegmentScan(scan, perception_config.segmentation());
    std::vector<bool> used(clusters.size(), false);
    for (const auto& l : labels) {
      int best = -1;
      double best_d = match_radius_m;
      for (size_t i = 0; i < clusters.size(); ++i) {
        const double d = std::hypot(clusters[i].mean_x - l.x, clusters[i].mean_y - l.y);
        if (!used[i] && d <= best_d) {
          best_d = d;
          best = static_cast<int>(i);
        }
      }
      if (best < 0) continue;
      used[best] = true;
      ++stats->matched;
      out.push_back(DescribeCluster(clusters[best], scan, /*is_leg=*/true, group));
    }
  };
  if (auto s = bag::ReadBag(path, {"/training_scan", "/leg_cluster_positions"}, v); !s.ok()) {
    return s;
  }
  if (stats->scans == 0) return absl::NotFoundError(absl::StrCat(path, ": no /training_scan"));
  return out;
}

absl::StatusOr<std::vector<LabelledCluster>> LoadNegativeBag(
    const std::string& path, const std::vector<std::string>& topics, int base_group,
    const v1::PerceptionConfig& perception_config, double max_range_m) {
  std::vector<LabelledCluster> out;
  bag::BagVisitor v;
  v.on_scan = [&](const std::string& topic, absl::Time, const std::string&, LaserScan scan) {
    int index = 0;
    for (size_t i = 0; i < topics.size(); ++i) {
      if (topics[i] == topic) index = static_cast<int>(i);
    }
    perception::RemoveShadowPoints(perception_config.shadow_filter(), &scan);
    for (const auto& c : perception::SegmentScan(scan, perception_config.segmentation())) {
      if (std::hypot(c.mean_x, c.mean_y) > max_range_m) continue;
      out.push_back(DescribeCluster(c, scan, /*is_leg=*/false, base_group + index));
    }
  };
  RETURN_IF_ERROR(bag::ReadBag(path, topics, v));
  if (out.empty())
    return absl::NotFoundError(absl::StrCat(path, ": no clusters on ", topics.size(), " topics"));
  return out;
}

}  // namespace legd::train
