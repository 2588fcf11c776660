#pragma once

#include <cmath>

namespace legd {

// A 2-D rigid transform, p' = R(yaw) p + (x, y): the pose of one frame in
// another (the LiDAR on the base, the base in the odometry frame). Header
// only: the pure libraries and the edges share it.
struct Rigid2 {
  double x = 0, y = 0, yaw = 0;

  void Apply(double px, double py, double* ox, double* oy) const {
    Rotate(px, py, ox, oy);
    *ox += x;
    *oy += y;
  }
  void Rotate(double vx, double vy, double* ox, double* oy) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    *ox = c * vx - s * vy;
    *oy = s * vx + c * vy;
  }
  // This after `inner`: (this * inner)(p) = this(inner(p)); the base's pose
  // in odom times the sensor's pose on the base is the sensor's in odom.
  Rigid2 operator*(const Rigid2& inner) const {
    Rigid2 r;
    Apply(inner.x, inner.y, &r.x, &r.y);
    r.yaw = yaw + inner.yaw;
    return r;
  }
  Rigid2 Inverse() const {
    Rigid2 r{0, 0, -yaw};
    r.Rotate(-x, -y, &r.x, &r.y);
    return r;
  }
};

}  // namespace legd
