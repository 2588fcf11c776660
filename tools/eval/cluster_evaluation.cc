#include "tools/eval/cluster_evaluation.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "tools/train/labelled_clusters.h"

namespace legd::eval {

absl::StatusOr<ClusterEvaluation> EvaluateOnClusters(
    const ClusterData& data, const perception::LegClassifierInterface& classifier,
    const v1::PerceptionConfig& perception,
    const std::function<void(const std::string&)>& progress) {
  ClusterEvaluation out;
  std::vector<perception::ClusterFeatures> pos, neg;
  for (const std::string& path : data.positive_bags) {
    train::PositiveBagStats st;
    ASSIGN_OR_RETURN(auto got,
                     train::LoadPositiveBag(path, 0, perception, data.match_radius_m, &st));
    for (const auto& c : got) pos.push_back(c.features);
    out.scans += st.scans;
    out.labels += st.labels;
    progress(absl::StrFormat("%s: %d scans, %d of %d leg labels matched a cluster", path, st.scans,
                             st.matched, st.labels));
  }
  if (pos.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "no labelled leg cluster in ", absl::StrJoin(data.positive_bags, ", "),
        " (want LaserScans on /training_scan after PoseArrays on /leg_cluster_positions)"));
  }
  const std::vector<std::string>& negative_bags =
      data.negative_bags.empty() ? data.positive_bags : data.negative_bags;
  for (const std::string& path : negative_bags) {
    auto got = train::LoadNegativeBag(path, data.negative_topics, 0, perception, data.max_range_m);
    if (!got.ok() && !absl::IsNotFound(got.status())) return got.status();  // NOT_FOUND: none here
    const size_t n = got.ok() ? got->size() : 0;
    if (got.ok()) {
      for (const auto& c : *got) neg.push_back(c.features);
    }
    progress(absl::StrFormat("%s: %d clutter clusters within %.1f m on %s", path, n,
                             data.max_range_m, absl::StrJoin(data.negative_topics, ",")));
  }
  if (neg.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "no negative cluster within ", data.max_range_m, " m on ",
        absl::StrJoin(data.negative_topics, ","), " in ", absl::StrJoin(negative_bags, ", "),
        " (name the people-free scans with --negative_topics)"));
  }
  out.scores = train::Score(classifier, pos, neg);
  out.positives = pos.size();
  out.negatives = neg.size();
  return out;
}

}  // namespace legd::eval
