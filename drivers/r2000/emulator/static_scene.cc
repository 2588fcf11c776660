#include <algorithm>
#include <cmath>
#include <limits>

#include "drivers/r2000/emulator/scan_scene.h"

namespace legd::r2000 {
namespace {

struct Circle {
  double x, y, r;
};

// Distance along the unit ray (dx, dy) from the origin to a circle, or +inf.
double RayCircle(double dx, double dy, const Circle& c) {
  const double b = dx * c.x + dy * c.y;
  const double disc = b * b - (c.x * c.x + c.y * c.y - c.r * c.r);
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = b - std::sqrt(disc);
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

}  // namespace

void StaticScene::Render(double /*time_s*/, uint16_t /*scan_number*/, int samples,
                         std::vector<float>* ranges_m, std::vector<float>* amplitudes) {
  // Room walls at x = -3, x = 7, y = -4, y = 4 (sensor at the origin).
  constexpr double kXMin = -3, kXMax = 7, kYMin = -4, kYMax = 4;
  static constexpr Circle kObjects[] = {{2.0, 1.5, 0.15}, {2.5, -0.95, 0.06}, {2.5, -0.70, 0.06}};
  ranges_m->resize(samples);
  amplitudes->resize(samples);
  for (int i = 0; i < samples; ++i) {
    const double a = -M_PI + 2 * M_PI * i / samples;
    const double dx = std::cos(a), dy = std::sin(a);
    double t = std::numeric_limits<double>::infinity();
    if (dx > 1e-12) t = std::min(t, kXMax / dx);
    if (dx < -1e-12) t = std::min(t, kXMin / dx);
    if (dy > 1e-12) t = std::min(t, kYMax / dy);
    if (dy < -1e-12) t = std::min(t, kYMin / dy);
    for (const Circle& c : kObjects) t = std::min(t, RayCircle(dx, dy, c));
    (*ranges_m)[i] = static_cast<float>(t);
    (*amplitudes)[i] = static_cast<float>(std::clamp(4000.0 / (1.0 + t), 32.0, 4095.0));
  }
}

}  // namespace legd::r2000
