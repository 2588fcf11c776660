#include "server/perception/geometric_classifier.h"

#include <algorithm>
#include <cmath>

namespace legd::perception {

LegScore GeometricClassifier::Classify(const ClusterFeatures& f) const {
  constexpr double kScaleM = 0.01;
  // Signed margins in metres (points: one point counts as 1 cm).
  const double margins[] = {
      f.width_m - rules_.min_width_m(),       rules_.max_width_m() - f.width_m,
      rules_.max_girth_m() - f.girth_m,       (f.num_points - rules_.min_points()) * kScaleM,
      rules_.max_distance_m() - f.distance_m,
  };
  const double m = *std::min_element(std::begin(margins), std::end(margins));
  LegScore s;
  s.score = 1.0 / (1.0 + std::exp(-m / kScaleM));
  s.is_leg = m >= 0;
  s.decision_value = m;
  s.density_weight = s.score;
  return s;
}

}  // namespace legd::perception
