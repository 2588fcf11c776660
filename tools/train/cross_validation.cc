#include "tools/train/cross_validation.h"

#include <algorithm>
#include <set>

#include "base/status_macros.h"
#include "tools/train/roc.h"

namespace legd::train {

std::vector<Fold> MakeFolds(const std::vector<LabelledCluster>& positives,
                            const std::vector<LabelledCluster>& negatives,
                            const std::vector<LabelledCluster>& train_only_positives,
                            const std::vector<LabelledCluster>& train_only_negatives) {
  std::set<int> pos_groups, neg_groups;
  for (const auto& p : positives) pos_groups.insert(p.group);
  for (const auto& n : negatives) neg_groups.insert(n.group);
  const std::vector<int> pg(pos_groups.begin(), pos_groups.end());
  const std::vector<int> ng(neg_groups.begin(), neg_groups.end());
  std::vector<Fold> folds(pg.size());
  for (size_t f = 0; f < pg.size(); ++f) {
    const int held_neg = ng.empty() ? -1 : ng[f % ng.size()];
    for (const auto& p : positives) {
      (p.group == pg[f] ? folds[f].test_pos : folds[f].train_pos).push_back(p.features);
    }
    for (const auto& n : negatives) {
      (n.group == held_neg ? folds[f].test_neg : folds[f].train_neg).push_back(n.features);
    }
    for (const auto& p : train_only_positives) {
      if (p.group != pg[f]) folds[f].train_pos.push_back(p.features);
    }
    for (const auto& n : train_only_negatives) {
      if (n.group != held_neg) folds[f].train_neg.push_back(n.features);
    }
  }
  return folds;
}

Evaluation Score(const perception::LegClassifierInterface& classifier,
                 const std::vector<perception::ClusterFeatures>& positives,
                 const std::vector<perception::ClusterFeatures>& negatives) {
  std::vector<double> sp, sn;
  int tp = 0, fp = 0;
  for (const auto& x : positives) {
    const auto s = classifier.Classify(x);
    sp.push_back(s.decision_value);
    tp += s.is_leg;
  }
  for (const auto& x : negatives) {
    const auto s = classifier.Classify(x);
    sn.push_back(s.decision_value);
    fp += s.is_leg;
  }
  Evaluation e;
  e.roc_auc = RocAuc(sp, sn);
  e.tpr_at_1pct = TprAtFpr(sp, sn, 0.01);
  e.tpr_at_5pct = TprAtFpr(sp, sn, 0.05);
  e.decision_tpr = sp.empty() ? 0 : static_cast<double>(tp) / sp.size();
  e.decision_fpr = sn.empty() ? 0 : static_cast<double>(fp) / sn.size();
  return e;
}

absl::StatusOr<Evaluation> CrossValidate(const std::vector<Fold>& folds,
                                         const ClassifierMaker& make) {
  Evaluation e;
  if (folds.empty()) return e;
  for (const auto& f : folds) {
    ASSIGN_OR_RETURN(auto clf, make(f.train_pos, f.train_neg));
    const Evaluation fold = Score(*clf, f.test_pos, f.test_neg);
    e.roc_auc += fold.roc_auc;
    e.tpr_at_1pct += fold.tpr_at_1pct;
    e.tpr_at_5pct += fold.tpr_at_5pct;
    e.decision_tpr += fold.decision_tpr;
    e.decision_fpr += fold.decision_fpr;
  }
  const double k = static_cast<double>(folds.size());
  e.roc_auc /= k;
  e.tpr_at_1pct /= k;
  e.tpr_at_5pct /= k;
  e.decision_tpr /= k;
  e.decision_fpr /= k;
  return e;
}

}  // namespace legd::train
