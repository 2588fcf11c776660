#include "tools/train/model_adaptation.h"

#include <algorithm>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "server/perception/svdd/svdd_classifier.h"

namespace legd::train {
namespace {

std::vector<perception::ClusterFeatures> FeaturesOf(const std::vector<LabelledCluster>& a,
                                                    const std::vector<LabelledCluster>& b = {}) {
  std::vector<perception::ClusterFeatures> out;
  out.reserve(a.size() + b.size());
  for (const auto* v : {&a, &b}) {
    for (const auto& c : *v) out.push_back(c.features);
  }
  return out;
}

absl::StatusOr<std::unique_ptr<perception::LegClassifierInterface>> Classifier(
    const v1::LegModel& m) {
  ASSIGN_OR_RETURN(auto c, perception::SvddClassifier::Create(m, 0.5));
  return std::unique_ptr<perception::LegClassifierInterface>(std::move(c));
}

void KeepAtMost(std::vector<LabelledCluster>* v, size_t n, std::mt19937_64* rng) {
  if (v->size() <= n) return;
  std::vector<size_t> idx(v->size());
  std::iota(idx.begin(), idx.end(), 0);
  std::shuffle(idx.begin(), idx.end(), *rng);
  idx.resize(n);
  std::sort(idx.begin(), idx.end());
  std::vector<LabelledCluster> kept;
  kept.reserve(n);
  for (size_t i : idx) kept.push_back(std::move((*v)[i]));
  *v = std::move(kept);
}

}  // namespace

void ThinLabels(SelfLabels* labels, size_t max_positives, size_t max_negatives, uint64_t seed) {
  std::mt19937_64 rng(seed);
  KeepAtMost(&labels->positives, max_positives, &rng);
  KeepAtMost(&labels->negatives, max_negatives, &rng);
}

absl::StatusOr<SvddTrainOptions> TrainOptionsOf(const v1::LegModel& model) {
  const auto& s = model.summary();
  if (model.kind() == v1::MODEL_KIND_UNSPECIFIED || s.num_positives() == 0 || !(s.c() > 0)) {
    return absl::FailedPreconditionError(
        "the base model records no training settings (kind, C, targets)");
  }
  SvddTrainOptions o;
  o.kind = model.kind();
  o.feature_set = model.feature_set() == v1::FEATURE_SET_PAPER   ? perception::FeatureSet::kPaper
                  : model.feature_set() == v1::FEATURE_SET_SHAPE ? perception::FeatureSet::kShape
                                                                 : perception::FeatureSet::kRich;
  o.kernel = model.kernel();
  o.gamma = model.gamma();
  o.knn_k = static_cast<int>(s.knn_k());
  o.nu = 1.0 / (s.c() * s.num_positives());  // C = 1 / (nu n_targets), svdd_trainer.h
  if (s.negative_c_ratio() > 0) o.negative_c_ratio = s.negative_c_ratio();
  o.seed = s.seed();
  return o;
}

absl::StatusOr<AdaptationResult> AdaptModel(const v1::LegModel& base,
                                            const std::vector<LabelledCluster>& positives,
                                            const std::vector<LabelledCluster>& negatives,
                                            const SelfLabels& recordings) {
  ASSIGN_OR_RETURN(auto options, TrainOptionsOf(base));
  if (recordings.positives.empty() || recordings.negatives.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the recordings gave ", recordings.positives.size(), " legs and ",
        recordings.negatives.size(), " clutter clusters to train on: both are needed"));
  }
  AdaptationResult r;
  ASSIGN_OR_RETURN(auto trained, TrainSvdd(FeaturesOf(positives, recordings.positives),
                                           FeaturesOf(negatives, recordings.negatives), options));
  r.model = std::move(trained);

  ASSIGN_OR_RETURN(auto before, Classifier(base));
  ASSIGN_OR_RETURN(auto after, Classifier(r.model));
  const auto held_pos = FeaturesOf(recordings.held_out_positives),
             held_neg = FeaturesOf(recordings.held_out_negatives);
  if (!held_pos.empty() && !held_neg.empty()) {
    r.held_out_before = Score(*before, held_pos, held_neg);
    r.held_out_after = Score(*after, held_pos, held_neg);
  }

  const ClassifierMaker make =
      [&](const auto& tp,
          const auto& tn) -> absl::StatusOr<std::unique_ptr<perception::LegClassifierInterface>> {
    ASSIGN_OR_RETURN(auto m, TrainSvdd(tp, tn, options));
    return Classifier(m);
  };
  ASSIGN_OR_RETURN(auto shipped_before, CrossValidate(MakeFolds(positives, negatives), make));
  ASSIGN_OR_RETURN(
      auto shipped_after,
      CrossValidate(MakeFolds(positives, negatives, recordings.positives, recordings.negatives),
                    make));
  r.shipped_before = shipped_before;
  r.shipped_after = shipped_after;
  return r;
}

}  // namespace legd::train
