#include "server/perception/svdd/svdd_classifier.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace legd::perception {
namespace {

constexpr int kMaxDims = 64;

bool AllFinite(const google::protobuf::RepeatedField<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

absl::StatusOr<std::unique_ptr<SvddClassifier>> SvddClassifier::Create(const v1::LegModel& model,
                                                                       double score_threshold) {
  auto bad = [](const std::string& why) {
    return absl::InvalidArgumentError(absl::StrCat("leg model: ", why));
  };
  std::unique_ptr<SvddClassifier> c(new SvddClassifier(model));
  switch (model.feature_set()) {
    case v1::FEATURE_SET_PAPER:
      c->set_ = FeatureSet::kPaper;
      break;
    case v1::FEATURE_SET_RICH:
      c->set_ = FeatureSet::kRich;
      break;
    case v1::FEATURE_SET_SHAPE:
      c->set_ = FeatureSet::kShape;
      break;
    default:
      return bad("unknown feature set");
  }
  switch (model.kernel()) {
    case v1::KERNEL_KIND_RBF:
      c->kernel_ = KernelType::kRbf;
      break;
    case v1::KERNEL_KIND_LINEAR:
      c->kernel_ = KernelType::kLinear;
      break;
    default:
      return bad("unknown kernel");
  }
  if (model.kind() == v1::MODEL_KIND_UNSPECIFIED) return bad("unknown model kind");
  c->dims_ = static_cast<int>(FeatureNames(c->set_).size());
  if (c->dims_ > kMaxDims) return bad("too many features");
  if (model.feature_mean_size() != c->dims_ || model.feature_scale_size() != c->dims_) {
    return bad(absl::StrCat("normalisation has ", model.feature_mean_size(), "/",
                            model.feature_scale_size(), " entries, the feature set ", c->dims_));
  }
  if (!AllFinite(model.feature_mean()) || !AllFinite(model.feature_scale())) {
    return bad("non-finite normalisation");
  }
  for (double s : model.feature_scale()) {
    if (!(s > 0)) return bad("feature scale must be > 0");
  }
  if (model.support_vectors_size() == 0) return bad("no support vectors");
  if (!std::isfinite(model.r_squared()) || !std::isfinite(model.self_term()) ||
      !std::isfinite(model.gamma()) || !std::isfinite(model.score_slope()) ||
      !std::isfinite(model.density_max_knn_distance())) {
    return bad("non-finite parameter");
  }
  const int n = model.support_vectors_size();
  c->sv_.resize(n, c->dims_);
  c->coef_.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto& sv = model.support_vectors(i);
    if (sv.x_size() != c->dims_ || !AllFinite(sv.x()) || !std::isfinite(sv.coefficient())) {
      return bad(absl::StrCat("support vector ", i, " is malformed"));
    }
    for (int d = 0; d < c->dims_; ++d) c->sv_(i, d) = sv.x(d);
    c->coef_(i) = sv.coefficient();
  }
  c->density_ref_.resize(model.density_reference_size(), c->dims_);
  for (int i = 0; i < model.density_reference_size(); ++i) {
    const auto& r = model.density_reference(i);
    if (r.x_size() != c->dims_ || !AllFinite(r.x())) {
      return bad(absl::StrCat("density reference ", i, " is malformed"));
    }
    for (int d = 0; d < c->dims_; ++d) c->density_ref_(i, d) = r.x(d);
  }
  c->score_threshold_ = score_threshold;
  return c;
}

std::string SvddClassifier::name() const {
  switch (model_.kind()) {
    case v1::MODEL_KIND_SVDD:
      return "svdd";
    case v1::MODEL_KIND_DWSVDD:
      return "dwsvdd";
    default:
      return "default";
  }
}

namespace {

// |ref_j - z|^2 for every row j of a column-major reference matrix.
Eigen::ArrayXf SquaredDistances(const Eigen::MatrixXf& ref, const double* z) {
  Eigen::ArrayXf d2 = (ref.col(0).array() - static_cast<float>(z[0])).square();
  for (Eigen::Index c = 1; c < ref.cols(); ++c) {
    d2 += (ref.col(c).array() - static_cast<float>(z[c])).square();
  }
  return d2;
}

// The k-th smallest value (1-based). For the few neighbours density weights
// use, one pass keeping the k smallest so far in order: most values are
// refused by one comparison, where selection would move them all.
float KthSmallest(const Eigen::ArrayXf& v, int k) {
  constexpr int kSmallK = 16;
  if (k > kSmallK) {
    Eigen::ArrayXf copy = v;
    std::nth_element(copy.data(), copy.data() + (k - 1), copy.data() + copy.size());
    return copy(k - 1);
  }
  float best[kSmallK];
  int have = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const float x = v(i);
    if (have == k && !(x < best[k - 1])) continue;
    int j = have < k ? have++ : k - 1;
    for (; j > 0 && best[j - 1] > x; --j) best[j] = best[j - 1];
    best[j] = x;
  }
  return best[k - 1];
}

}  // namespace

double SvddClassifier::Distance2(const double* z) const {
  // All support vectors at once with a vectorised exp: this is the per-scan
  // hot spot of the kernel classifiers.
  double acc;
  if (kernel_ == KernelType::kLinear) {
    const Eigen::Map<const Eigen::VectorXd> zv(z, dims_);
    acc = coef_.matrix().cast<double>().dot(sv_.cast<double>() * zv);
  } else {
    const float g = static_cast<float>(model_.gamma());
    // Evaluated in float first: a cast inside the expression would make
    // Eigen fall back to one scalar expf per support vector.
    const Eigen::ArrayXf terms = coef_ * (-g * SquaredDistances(sv_, z)).exp();
    acc = terms.cast<double>().sum();
  }
  return KernelValue(kernel_, model_.gamma(), z, z, dims_) - 2.0 * acc + model_.self_term();
}

double SvddClassifier::DensityWeight(const double* z) const {
  const int n = static_cast<int>(density_ref_.rows());
  const double dmax = model_.density_max_knn_distance();
  if (n == 0 || !(dmax > 0)) return 1.0;
  const Eigen::ArrayXf d2 = SquaredDistances(density_ref_, z);
  const int k = std::clamp(static_cast<int>(model_.density_k()), 1, n);
  const double dk = std::sqrt(static_cast<double>(KthSmallest(d2, k)));
  return std::clamp(1.0 - dk / dmax, 0.0, 1.0);
}

LegScore SvddClassifier::Classify(const ClusterFeatures& f) const {
  const std::vector<double> x = FeatureVector(f, set_);
  double z[kMaxDims];
  for (int d = 0; d < dims_; ++d) z[d] = (x[d] - model_.feature_mean(d)) / model_.feature_scale(d);
  const double d2 = Distance2(z);
  const double r2 = model_.r_squared();
  // Relative margin, so the slope means the same for any R^2.
  const double margin = (r2 - d2) / (std::abs(r2) > 1e-12 ? std::abs(r2) : 1.0);
  LegScore s;
  s.score = 1.0 / (1.0 + std::exp(-model_.score_slope() * margin));
  if (!std::isfinite(s.score)) s.score = margin > 0 ? 1.0 : 0.0;
  s.is_leg = s.score >= score_threshold_;
  s.decision_value = r2 - d2;
  s.density_weight = DensityWeight(z);
  return s;
}

}  // namespace legd::perception
