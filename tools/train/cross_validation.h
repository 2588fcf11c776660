#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "server/perception/leg_classifier_interface.h"
#include "tools/train/labelled_clusters.h"

namespace legd::train {

// Leave-one-bag-out folds: fold f holds out positive group f and negative
// group f mod (number of negative groups). Frames within one bag are strongly
// correlated, so splitting by frame would overstate accuracy.
struct Fold {
  std::vector<perception::ClusterFeatures> train_pos, train_neg, test_pos, test_neg;
};
//
// train_only_positives / train_only_negatives (augmented copies) join the
// training side of every fold that does not hold out their group, and are
// never scored: the held-out figures stay those of real recordings.
std::vector<Fold> MakeFolds(const std::vector<LabelledCluster>& positives,
                            const std::vector<LabelledCluster>& negatives,
                            const std::vector<LabelledCluster>& train_only_positives = {},
                            const std::vector<LabelledCluster>& train_only_negatives = {});

struct Evaluation {
  double roc_auc = 0;  // of CrossValidate: means over folds
  double tpr_at_1pct = 0;
  double tpr_at_5pct = 0;
  double decision_tpr = 0;  // at the classifier's own decision (is_leg)
  double decision_fpr = 0;
};

// Scores one classifier on labelled clusters by decision value: ROC AUC, TPR
// at 1 % and 5 % FPR, and TPR / FPR at its own decision (is_leg).
Evaluation Score(const perception::LegClassifierInterface& classifier,
                 const std::vector<perception::ClusterFeatures>& positives,
                 const std::vector<perception::ClusterFeatures>& negatives);

// Builds a classifier from a fold's training data.
using ClassifierMaker =
    std::function<absl::StatusOr<std::unique_ptr<perception::LegClassifierInterface>>(
        const std::vector<perception::ClusterFeatures>& train_pos,
        const std::vector<perception::ClusterFeatures>& train_neg)>;

// Trains on each fold and scores its held-out clusters by decision value.
absl::StatusOr<Evaluation> CrossValidate(const std::vector<Fold>& folds,
                                         const ClassifierMaker& make);

}  // namespace legd::train
