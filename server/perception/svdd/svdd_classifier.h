#pragma once

#include <memory>

#include "absl/status/statusor.h"
#include "legd/v1/leg_model.pb.h"
#include "server/perception/leg_classifier_interface.h"
#include "server/perception/svdd/kernel.h"

namespace legd::perception {

// Any trained SVDD-family model (svdd, dwsvdd, default) at detection time:
// normalise the features, compute the kernel distance to the centre,
//   D(z) = K(z,z) - 2 sum_i c_i K(sv_i, z) + W,
// compare it with R^2 and report the calibrated score and rho.
class SvddClassifier final : public LegClassifierInterface {
 public:
  // Checks the model for consistency (sizes, finite values, known kinds).
  static absl::StatusOr<std::unique_ptr<SvddClassifier>> Create(const v1::LegModel& model,
                                                                double score_threshold);

  LegScore Classify(const ClusterFeatures& f) const override;
  std::string name() const override;
  // Every beam for a model on the shape features, which do not depend on
  // the laser; leg_tracker's spacing for the others.
  FeatureNeeds feature_needs() const override {
    return {set_ == FeatureSet::kRich, set_ == FeatureSet::kShape};
  }
  double detection_angle_increment_rad() const override {
    return set_ == FeatureSet::kShape ? 0.0 : kLegTrackerAngleIncrementRad;
  }

  // The kernel distance to the centre for already-normalised features.
  double Distance2(const double* z) const;
  // rho of normalised features against the stored reference (as DensityWeightOf).
  double DensityWeight(const double* z) const;
  const v1::LegModel& model() const { return model_; }

 private:
  explicit SvddClassifier(const v1::LegModel& model) : model_(model) {}
  v1::LegModel model_;
  FeatureSet set_ = FeatureSet::kPaper;
  KernelType kernel_ = KernelType::kRbf;
  int dims_ = 0;
  double score_threshold_ = 0.5;
  // Column-major on purpose: column c holds feature c of every support vector,
  // so the squared distances accumulate one feature at a time over
  // contiguous memory, which the compiler vectorises (no GEMV setup cost for
  // these tiny dimensions).
  // Single precision for the kernel sums: SSE does four float exps per
  // instruction against two doubles, and 1e-7 relative error in K is far
  // below anything a leg decision could notice. Training's calibration
  // goes through this same code, so scores match what legd computes.
  Eigen::MatrixXf sv_;
  Eigen::ArrayXf coef_;
  Eigen::MatrixXf density_ref_;
};

}  // namespace legd::perception
