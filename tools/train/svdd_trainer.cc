#include "tools/train/svdd_trainer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "server/perception/svdd/density_weight.h"
#include "server/perception/svdd/kernel.h"
#include "server/perception/svdd/smo_solver.h"
#include "server/perception/svdd/svdd_classifier.h"

namespace legd::train {
namespace {

using perception::RowMatrix;

RowMatrix Normalised(const std::vector<perception::ClusterFeatures>& items,
                     perception::FeatureSet set, const std::vector<double>& mean,
                     const std::vector<double>& scale) {
  const int d = static_cast<int>(mean.size());
  RowMatrix X(items.size(), d);
  for (size_t i = 0; i < items.size(); ++i) {
    const auto v = perception::FeatureVector(items[i], set);
    for (int c = 0; c < d; ++c) X(i, c) = (v[c] - mean[c]) / scale[c];
  }
  return X;
}

// Slope a of p = sigmoid(a m) maximising the likelihood of labels y given
// margins m (Newton's method on a concave 1-D problem).
double FitSlope(const std::vector<double>& m, const std::vector<int>& y) {
  double a = 1.0;
  for (int it = 0; it < 100; ++it) {
    double g = 0, h = 0;
    for (size_t i = 0; i < m.size(); ++i) {
      const double p = 1.0 / (1.0 + std::exp(-a * m[i]));
      g += (y[i] - p) * m[i];
      h += p * (1 - p) * m[i] * m[i];
    }
    if (!(h > 1e-12)) break;
    const double step = g / h;
    a = std::clamp(a + step, 1e-3, 1e4);
    if (std::abs(step) < 1e-9) break;
  }
  return a;
}

absl::StatusOr<v1::LegModel> TrainSvddImpl(
    const std::vector<perception::ClusterFeatures>& targets,
    const std::vector<perception::ClusterFeatures>& negatives_in, const SvddTrainOptions& o,
    const DensityOverride* rho_override);

}  // namespace

absl::StatusOr<v1::LegModel> TrainSvdd(const std::vector<perception::ClusterFeatures>& targets,
                                       const std::vector<perception::ClusterFeatures>& negatives,
                                       const SvddTrainOptions& o) {
  return TrainSvddImpl(targets, negatives, o, nullptr);
}

absl::StatusOr<v1::LegModel> TrainSvddWithDensity(
    const std::vector<perception::ClusterFeatures>& targets,
    const std::vector<perception::ClusterFeatures>& negatives, const SvddTrainOptions& o,
    const DensityOverride& rho) {
  return TrainSvddImpl(targets, negatives, o, &rho);
}

namespace {

absl::StatusOr<v1::LegModel> TrainSvddImpl(
    const std::vector<perception::ClusterFeatures>& targets,
    const std::vector<perception::ClusterFeatures>& negatives_in, const SvddTrainOptions& o,
    const DensityOverride* rho_override) {
  if (targets.size() < 2) return absl::InvalidArgumentError("SVDD: need at least 2 targets");
  if (!(o.nu > 0 && o.nu <= 1)) return absl::InvalidArgumentError("SVDD: nu must be in (0, 1]");
  const auto set = o.feature_set;
  const auto names = perception::FeatureNames(set);
  const int d = static_cast<int>(names.size());
  const int n_t = static_cast<int>(targets.size());

  // Normalisation from the targets.
  std::vector<double> mean(d, 0), scale(d, 0);
  for (const auto& t : targets) {
    const auto v = perception::FeatureVector(t, set);
    for (int c = 0; c < d; ++c) mean[c] += v[c] / n_t;
  }
  for (const auto& t : targets) {
    const auto v = perception::FeatureVector(t, set);
    for (int c = 0; c < d; ++c) scale[c] += (v[c] - mean[c]) * (v[c] - mean[c]) / n_t;
  }
  for (double& s : scale) s = s > 1e-24 ? std::sqrt(s) : 1.0;  // constant feature: leave as is

  // Seeded subsample of the negatives.
  std::mt19937_64 rng(o.seed);
  std::vector<perception::ClusterFeatures> negatives = negatives_in;
  if (static_cast<int>(negatives.size()) > o.max_negatives) {
    std::shuffle(negatives.begin(), negatives.end(), rng);
    negatives.resize(o.max_negatives);
  }
  const bool use_negatives = o.kind == v1::MODEL_KIND_DEFAULT && !negatives.empty();

  const RowMatrix T = Normalised(targets, set, mean, scale);
  const RowMatrix N = Normalised(negatives, set, mean, scale);

  std::vector<double> rho_t(n_t, 1.0), rho_n(N.rows(), 1.0);
  double dmax = 0;
  const int k = std::max(1, std::min(o.knn_k, n_t - 1));
  {
    ASSIGN_OR_RETURN(auto knn, perception::KthNeighbourDistances(T, k));
    dmax = *std::max_element(knn.begin(), knn.end());
    if (o.kind != v1::MODEL_KIND_SVDD) rho_t = perception::DensityWeights(knn);
  }
  if (use_negatives && N.rows() > k) {
    ASSIGN_OR_RETURN(auto knn, perception::KthNeighbourDistances(N, k));
    rho_n = perception::DensityWeights(knn);
  }
  if (rho_override != nullptr) {
    if (rho_override->targets.size() != rho_t.size() ||
        (use_negatives && rho_override->negatives.size() != rho_n.size())) {
      return absl::InvalidArgumentError("SVDD: density override has the wrong size");
    }
    rho_t = rho_override->targets;
    if (use_negatives) rho_n = rho_override->negatives;
  }

  const double C = 1.0 / (o.nu * n_t);
  const int n = n_t + (use_negatives ? static_cast<int>(N.rows()) : 0);
  RowMatrix X(n, d);
  X.topRows(n_t) = T;
  perception::SmoProblem problem;
  problem.label.assign(n, 1);
  problem.upper.resize(n);
  for (int i = 0; i < n_t; ++i) problem.upper[i] = C * rho_t[i];
  if (use_negatives) {
    X.bottomRows(N.rows()) = N;
    for (int i = 0; i < N.rows(); ++i) {
      problem.label[n_t + i] = -1;
      problem.upper[n_t + i] = o.negative_c_ratio * C * rho_n[i];
    }
  }
  const auto ktype = o.kernel == v1::KERNEL_KIND_LINEAR ? perception::KernelType::kLinear
                                                        : perception::KernelType::kRbf;
  problem.kernel = perception::GramMatrix(ktype, o.gamma, X);
  perception::SmoOptions so;
  so.tolerance = o.smo_tolerance;
  so.max_iterations = o.smo_max_iterations;
  ASSIGN_OR_RETURN(auto solved, perception::SolveSvddDual(problem, so));

  v1::LegModel m;
  m.set_kind(o.kind);
  m.set_feature_set(set == perception::FeatureSet::kPaper   ? v1::FEATURE_SET_PAPER
                    : set == perception::FeatureSet::kShape ? v1::FEATURE_SET_SHAPE
                                                            : v1::FEATURE_SET_RICH);
  for (const auto& nm : names) m.add_feature_names(nm);
  for (int c = 0; c < d; ++c) {
    m.add_feature_mean(mean[c]);
    m.add_feature_scale(scale[c]);
  }
  m.set_kernel(o.kernel);
  m.set_gamma(o.gamma);
  for (int i = 0; i < n; ++i) {
    const double coef = problem.label[i] * solved.alpha[i];
    if (coef == 0) continue;
    auto* sv = m.add_support_vectors();
    for (int c = 0; c < d; ++c) sv->add_x(X(i, c));
    sv->set_coefficient(coef);
  }
  m.set_r_squared(solved.r_squared);
  m.set_self_term(solved.self_term);
  m.set_score_slope(10.0);  // replaced below when negatives exist to calibrate on

  // Density reference: a seeded sample of the normalised targets.
  std::vector<int> idx(n_t);
  std::iota(idx.begin(), idx.end(), 0);
  std::shuffle(idx.begin(), idx.end(), rng);
  idx.resize(std::min(n_t, o.density_reference_size));
  std::sort(idx.begin(), idx.end());
  for (int i : idx) {
    auto* r = m.add_density_reference();
    for (int c = 0; c < d; ++c) r->add_x(T(i, c));
  }
  m.set_density_k(k);
  m.set_density_max_knn_distance(dmax);

  auto* s = m.mutable_summary();
  s->set_seed(o.seed);
  s->set_num_positives(n_t);
  s->set_num_negatives(use_negatives ? static_cast<uint32_t>(N.rows()) : 0);
  s->set_c(C);
  s->set_negative_c_ratio(use_negatives ? o.negative_c_ratio : 0);
  s->set_knn_k(k);
  s->set_smo_iterations(solved.iterations);
  s->set_smo_converged(solved.converged);

  if (!negatives.empty()) {
    ASSIGN_OR_RETURN(auto clf, perception::SvddClassifier::Create(m, 0.5));
    std::vector<double> margins;
    std::vector<int> labels;
    const double r2 = std::abs(m.r_squared()) > 1e-12 ? std::abs(m.r_squared()) : 1.0;
    for (int i = 0; i < n_t; ++i) {
      margins.push_back((m.r_squared() - (clf)->Distance2(T.row(i).data())) / r2);
      labels.push_back(1);
    }
    for (int i = 0; i < N.rows(); ++i) {
      margins.push_back((m.r_squared() - (clf)->Distance2(N.row(i).data())) / r2);
      labels.push_back(0);
    }
    m.set_score_slope(FitSlope(margins, labels));
  }
  return m;
}

}  // namespace
}  // namespace legd::train
