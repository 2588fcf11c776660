#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/rigid2.h"

namespace legd::sim {

struct Vec2 {
  double x = 0, y = 0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double Norm(Vec2 a) { return std::hypot(a.x, a.y); }

// Distance along the ray origin + t·dir (|dir| = 1) to the first hit, or
// +inf. Hits behind the origin (t <= 0) do not count; a ray starting inside
// a circle hits its far side.
inline double RayCircle(Vec2 origin, Vec2 dir, Vec2 center, double radius) {
  const Vec2 oc = center - origin;
  const double b = Dot(dir, oc);
  const double disc = b * b - (Dot(oc, oc) - radius * radius);
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double s = std::sqrt(disc);
  if (b - s > 0) return b - s;
  if (b + s > 0) return b + s;
  return std::numeric_limits<double>::infinity();
}

inline double RaySegment(Vec2 origin, Vec2 dir, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double denom = Cross(dir, e);
  if (std::abs(denom) < 1e-12) return std::numeric_limits<double>::infinity();  // parallel
  const Vec2 ao = a - origin;
  const double t = Cross(ao, e) / denom;
  const double u = Cross(ao, dir) / denom;
  if (t > 0 && u >= 0 && u <= 1) return t;
  return std::numeric_limits<double>::infinity();
}

// Distance from p to the segment a-b.
inline double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double len2 = Dot(e, e);
  const double u = len2 > 0 ? std::clamp(Dot(p - a, e) / len2, 0.0, 1.0) : 0.0;
  return Norm(p - (a + u * e));
}

}  // namespace legd::sim
