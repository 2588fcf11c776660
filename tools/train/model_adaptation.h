#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/leg_model.pb.h"
#include "tools/train/cross_validation.h"
#include "tools/train/labelled_clusters.h"
#include "tools/train/self_labeller.h"
#include "tools/train/svdd_trainer.h"

namespace legd::train {

// The hyper-parameters `model` was trained with, as far as it records them
// (kind, feature set, kernel, gamma, k, nu from C and the target count, the
// outliers' bound ratio): a retrained model differs from it only by data.
absl::StatusOr<SvddTrainOptions> TrainOptionsOf(const v1::LegModel& model);

// Keeps at most `max_positives` of the recordings' training legs and
// `max_negatives` of their clutter clusters, a seeded draw in recording
// order (the held-out sets stay whole): a minute of 20 Hz scans gives
// thousands of near-copies, and training costs grow with the square of
// the legs.
void ThinLabels(SelfLabels* labels, size_t max_positives, size_t max_negatives, uint64_t seed);

struct AdaptationResult {
  v1::LegModel model;  // the adapted model
  // The base and the adapted model on the recordings' held-out scans
  // (self-labelled, never trained on).
  Evaluation held_out_before, held_out_after;
  // Leave-one-bag-out on the shipped labelled set, without and with the
  // recordings' clusters joining every fold's training side: what the
  // adaptation costs on the lasers the model already knew.
  Evaluation shipped_before, shipped_after;
};

// Retrains `base`'s kind of model, with its hyper-parameters, on the shipped
// labelled clusters plus the recordings' self-labelled training clusters,
// and measures it against `base` as above.
absl::StatusOr<AdaptationResult> AdaptModel(const v1::LegModel& base,
                                            const std::vector<LabelledCluster>& positives,
                                            const std::vector<LabelledCluster>& negatives,
                                            const SelfLabels& recordings);

}  // namespace legd::train
