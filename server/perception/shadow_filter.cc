#include "server/perception/shadow_filter.h"

#include <cmath>
#include <vector>

namespace legd::perception {

int RemoveShadowPoints(const v1::ShadowFilterConfig& config, LaserScan* scan) {
  if (!config.enabled()) return 0;
  const int n = static_cast<int>(scan->ranges_m.size());
  const double dtheta = std::abs(scan->angle_increment_rad);
  const double sin_step = std::sin(dtheta), cos_step = std::cos(dtheta);
  const double tan_min = std::tan(config.min_angle_deg() * M_PI / 180.0);
  const int extra = static_cast<int>(config.neighbors());
  std::vector<bool> remove(n, false);
  for (int i = 0; i + 1 < n; ++i) {
    const float a = scan->ranges_m[i], b = scan->ranges_m[i + 1];
    if (!scan->IsValidRange(a) || !scan->IsValidRange(b)) continue;
    const bool far_is_next = b > a;
    const double near = far_is_next ? a : b, far = far_is_next ? b : a;
    // In the nearer beam's frame the farther point lies at
    // (far·cos dθ, far·sin dθ); the segment's angle to the beam has
    // tangent far·sin dθ / (far·cos dθ − near).
    const double along = far * cos_step - near, across = far * sin_step;
    if (along <= 0 || across >= tan_min * along) continue;
    const int first = far_is_next ? i + 1 : i;
    const int step = far_is_next ? 1 : -1;
    for (int k = 0, j = first; k <= extra && j >= 0 && j < n; ++k, j += step) remove[j] = true;
  }
  int removed = 0;
  for (int i = 0; i < n; ++i) {
    if (remove[i] && scan->IsValidRange(scan->ranges_m[i])) {
      scan->ranges_m[i] = std::nanf("");
      ++removed;
    }
  }
  return removed;
}

}  // namespace legd::perception
