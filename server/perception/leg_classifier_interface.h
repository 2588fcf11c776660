#pragma once

#include <string>

#include "server/perception/cluster_features.h"

namespace legd::perception {

struct LegScore {
  double score = 0;  // calibrated, in [0, 1]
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
  // The features Classify reads beyond the outline and the basic ones
  // (cluster_features.h), so that detection computes only those. The
  // default, every one, is always right.
  struct FeatureNeeds {
    bool rich = true;   // AddRichFeatures
    bool shape = true;  // AddShapeFeatures
  };
  virtual FeatureNeeds feature_needs() const { return {}; }

  // The beam spacing detection should run at for this classifier (the
  // pipeline keeps every n-th beam to come closest, scan_decimation.h):
  // what it learnt from when its features depend on the laser, 0 (every
  // beam) when they do not.
  virtual double detection_angle_increment_rad() const { return kLegTrackerAngleIncrementRad; }

  // leg_tracker's training scans: 0.3516° (a Hokuyo UTM-30LX's 1081 beams over 270°).
  static constexpr double kLegTrackerAngleIncrementRad = 0.0061359;
};

}  // namespace legd::perception
