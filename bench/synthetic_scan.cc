#include "bench/synthetic_scan.h"

#include <cmath>
#include <random>
#include <vector>

#include "absl/time/time.h"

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

constexpr double kX0 = -7, kX1 = 7, kY0 = -4, kY1 = 6;  // the room

// A 360-degree scan of `objects` in the room, with 1 cm range noise.
LaserScan Render(const std::vector<Circle>& objects, int samples, std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0, 0.01);
  LaserScan s;
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / samples;
  s.range_min_m = 0.05;
  s.range_max_m = 30;
  s.ranges_m.resize(samples);
  for (int i = 0; i < samples; ++i) {
    const double a = s.BeamAngle(i), dx = std::cos(a), dy = std::sin(a);
    double t = HitRoom(dx, dy, kX0, kX1, kY0, kY1);
    for (const auto& o : objects) t = std::min(t, HitCircle(o, dx, dy));
    s.ranges_m[i] = static_cast<float>(t + noise(*rng));
  }
  return s;
}

// A point at a uniformly random bearing and a distance in [rmin, rmax].
std::pair<double, double> Place(std::mt19937_64* rng, double rmin, double rmax) {
  std::uniform_real_distribution<double> u(0, 1);
  const double a = 2 * M_PI * u(*rng), d = rmin + (rmax - rmin) * u(*rng);
  return {d * std::cos(a), d * std::sin(a)};
}

}  // namespace

std::vector<LaserScan> SyntheticCrowdSequence(int samples, int people, int clutter, int frames,
                                              uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  struct Walker {
    double x, y, vx, vy, phase;
  };
  std::vector<Walker> walkers;
  for (int p = 0; p < people; ++p) {
    const auto [x, y] = Place(&rng, 0.8, 5.0);
    const double heading = 2 * M_PI * u(rng), speed = 0.5 + u(rng);
    walkers.push_back(
        {x, y, speed * std::cos(heading), speed * std::sin(heading), 2 * M_PI * u(rng)});
  }
  std::vector<Circle> fixed;
  for (int c = 0; c < clutter; ++c) {
    const auto [x, y] = Place(&rng, 0.8, 6.0);
    fixed.push_back({x, y, 0.015 + 0.185 * u(rng)});
  }
  constexpr double kDt = 0.05, kStepHz = 1.8, kMargin = 0.5;
  std::vector<LaserScan> out;
  for (int k = 0; k < frames; ++k) {
    std::vector<Circle> objects = fixed;
    for (auto& w : walkers) {
      const double speed = std::hypot(w.vx, w.vy), hx = w.vx / speed, hy = w.vy / speed;
      const double swing = 0.15 * std::sin(w.phase + 2 * M_PI * kStepHz * k * kDt);
      for (double side : {-1.0, 1.0}) {
        // Legs 10 cm either side of the path, swinging in opposition along it.
        objects.push_back({w.x - side * 0.1 * hy + side * swing * hx,
                           w.y + side * 0.1 * hx + side * swing * hy, 0.06});
      }
      w.x += w.vx * kDt;
      w.y += w.vy * kDt;
      if (w.x < kX0 + kMargin || w.x > kX1 - kMargin) w.vx = -w.vx;
      if (w.y < kY0 + kMargin || w.y > kY1 - kMargin) w.vy = -w.vy;
    }
    LaserScan s = Render(objects, samples, &rng);
    s.sequence = static_cast<uint64_t>(k);
    s.acquisition_time = absl::UnixEpoch() + absl::Milliseconds(50 * k);
    out.push_back(std::move(s));
  }
  return out;
}

LaserScan SyntheticR2000Scan(int samples, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Circle> objects;
  for (int p = 0; p < 10; ++p) {
    const auto [x, y] = Place(&rng, 0.8, 6.0);
    const double heading = 2 * M_PI * u(rng), half = 0.1 + 0.1 * u(rng);
    objects.push_back({x + half * std::cos(heading), y + half * std::sin(heading), 0.06});
    objects.push_back({x - half * std::cos(heading), y - half * std::sin(heading), 0.06});
  }
  for (int c = 0; c < 30; ++c) {
    const auto [x, y] = Place(&rng, 0.8, 6.0);
    objects.push_back({x, y, 0.015 + 0.185 * u(rng)});
  }
  return Render(objects, samples, &rng);
}

}  // namespace legd::bench
