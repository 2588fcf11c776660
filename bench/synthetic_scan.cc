#include "bench/synthetic_scan.h"

#include <cmath>
#include <random>
#include <vector>

namespace legd::bench {
namespace {

struct Circle {
  double x, y, r;
};

// Distance along the unit ray (dx, dy) from the origin to the circle, or inf.
double HitCircle(const Circle& c, double dx, double dy) {
  const double b = dx * c.x + dy * c.y;
  const double disc = b * b - (c.x * c.x + c.y * c.y - c.r * c.r);
  if (disc < 0) return INFINITY;
  const double t = b - std::sqrt(disc);
  return t > 0 ? t : INFINITY;
}

// Axis-aligned room [x0, x1] x [y0, y1] around the sensor, seen from inside.
double HitRoom(double dx, double dy, double x0, double x1, double y0, double y1) {
  double t = INFINITY;
  if (dx > 0) t = std::min(t, x1 / dx);
  if (dx < 0) t = std::min(t, x0 / dx);
  if (dy > 0) t = std::min(t, y1 / dy);
  if (dy < 0) t = std::min(t, y0 / dy);
  return t;
}

}  // namespace

LaserScan SyntheticR2000Scan(int samples, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<Circle> objects;
  auto place = [&](double rmin, double rmax) {
    const double a = 2 * M_PI * u(rng), d = rmin + (rmax - rmin) * u(rng);
    return std::pair<double, double>{d * std::cos(a), d * std::sin(a)};
  };
  for (int p = 0; p < 10; ++p) {
    const auto [x, y] = place(0.8, 6.0);
    const double heading = 2 * M_PI * u(rng), half = 0.1 + 0.1 * u(rng);
    objects.push_back({x + half * std::cos(heading), y + half * std::sin(heading), 0.06});
    objects.push_back({x - half * std::cos(heading), y - half * std::sin(heading), 0.06});
  }
  for (int c = 0; c < 30; ++c) {
    const auto [x, y] = place(0.8, 6.0);
    objects.push_back({x, y, 0.015 + 0.185 * u(rng)});
  }
  LaserScan s;
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / samples;
  s.range_min_m = 0.05;
  s.range_max_m = 30;
  s.ranges_m.resize(samples);
  for (int i = 0; i < samples; ++i) {
    const double a = s.BeamAngle(i), dx = std::cos(a), dy = std::sin(a);
    double t = HitRoom(dx, dy, -7, 7, -4, 6);
    for (const auto& o : objects) t = std::min(t, HitCircle(o, dx, dy));
    s.ranges_m[i] = static_cast<float>(t + noise(rng));
  }
  return s;
}

}  // namespace legd::bench
