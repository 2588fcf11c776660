#pragma once

#include "legd/v1/perception.pb.h"
#include "server/perception/leg_classifier_interface.h"

namespace legd::perception {

// The rule-based baseline: a leg is 2-25 cm wide, at most 45 cm round, has at
// least 3 points and lies within reach (defaults in GeometricRules). The score
// is a sigmoid of the smallest margin to any rule, scaled by 1 cm, so 0.5 is
// exactly the rule boundary and the score ranks clusters for ROC curves.
class GeometricClassifier final : public LegClassifierInterface {
 public:
  explicit GeometricClassifier(const v1::GeometricRules& rules) : rules_(rules) {}
  LegScore Classify(const ClusterFeatures& f) const override;
  std::string name() const override { return "geometric"; }
  // Width, girth, points and distance: the basic features.
  FeatureNeeds feature_needs() const override { return {false, false}; }

 private:
  v1::GeometricRules rules_;
};

}  // namespace legd::perception
