#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/leg_model.pb.h"
#include "server/perception/cluster_features.h"

namespace legd::train {

struct SvddTrainOptions {
  v1::ModelKind kind = v1::MODEL_KIND_DWSVDD;
  perception::FeatureSet feature_set = perception::FeatureSet::kPaper;
  v1::KernelKind kernel = v1::KERNEL_KIND_RBF;
  // Target bound C = 1 / (nu * n_targets): nu is roughly the fraction of
  // targets allowed outside the description (Tax & Duin's 1/(nu N) reading).
  double nu = 0.1;
  // RBF gamma in normalised feature units; K = exp(-gamma |z - z'|^2).
  double gamma = 0.5;
  int knn_k = 10;                 // for the density weights
  double negative_c_ratio = 1.0;  // outlier bound = ratio * C (default kind only)
  int max_negatives = 2000;       // outliers are subsampled to this many (seeded)
  int density_reference_size = 256;
  uint64_t seed = 1;
  double smo_tolerance = 1e-5;
  int smo_max_iterations = 200000;
};

// Trains one SVDD-family model:
//  - svdd:    bounds C for every target; negatives only calibrate the score.
//  - dwsvdd:  bounds C * rho_i, rho from k-NN distances among the targets (Eq. 2).
//  - default: dwsvdd plus outliers with bounds ratio * C * rho_i (rho among the
//             outliers), entering the dual with opposite sign (SVDD-neg).
// Features are normalised by the targets' mean and standard deviation. The
// score slope is fitted by 1-D logistic regression of (R^2 - D)/R^2 on
// targets vs negatives, so 0.5 stays the model's own decision.
absl::StatusOr<v1::LegModel> TrainSvdd(const std::vector<perception::ClusterFeatures>& targets,
                                       const std::vector<perception::ClusterFeatures>& negatives,
                                       const SvddTrainOptions& options);

// The same with the density weights given instead of computed (one per
// target, and one per negative after subsampling when outliers are used), so
// tests can pin rho, e.g. to 1 everywhere.
struct DensityOverride {
  std::vector<double> targets;
  std::vector<double> negatives;
};
absl::StatusOr<v1::LegModel> TrainSvddWithDensity(
    const std::vector<perception::ClusterFeatures>& targets,
    const std::vector<perception::ClusterFeatures>& negatives, const SvddTrainOptions& options,
    const DensityOverride& rho);

}  // namespace legd::train
