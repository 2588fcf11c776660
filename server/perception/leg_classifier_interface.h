#pragma once

#include <string>

#include "server/perception/cluster_features.h"

namespace legd::perception {

struct LegScore {
  double score = 0;           // calibrated, in [0, 1]
  bool is_leg = false;
  double density_weight = 0;  // rho of the cluster against the training targets, [0, 1]
  // Uncalibrated decision value, larger = more leg-like (R^2 - D for the
  // kernel models, the smallest rule margin for geometric). For ranking, e.g.
  // ROC curves, where a saturated score would tie.
  double decision_value = 0;
};

// One interface for every leg classifier (geometric, svdd, dwsvdd, default).
// Pure and thread-compatible: Classify is const and touches no shared state.
class LegClassifierInterface {
 public:
  virtual ~LegClassifierInterface() = default;
  virtual LegScore Classify(const ClusterFeatures& features) const = 0;
  virtual std::string name() const = 0;
};

}  // namespace legd::perception
