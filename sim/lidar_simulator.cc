#include "sim/lidar_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legd::sim {

LidarSimulator::LidarSimulator(const v1::LidarSpec& spec, uint32_t seed)
    : spec_(spec), rng_(seed) {}

SimScan LidarSimulator::Scan(const World& world, int samples, const Rigid2& mount) {
  const int n = samples > 0 ? samples : spec_.samples_per_scan();
  SimScan out;
  out.time_s = world.time();
  out.robot = world.robot() * mount;
  out.ranges_m.resize(n);
  out.intensities.resize(n);
  std::vector<uint32_t> hit(n);
  const Vec2 origin{out.robot.x, out.robot.y};
  std::normal_distribution<double> noise(0.0, spec_.range_noise_m());
  const double max_range = spec_.max_range_m();
  for (int i = 0; i < n; ++i) {
    const double a = out.robot.yaw - M_PI + 2 * M_PI * i / n;
    double t = world.CastRay(origin, {std::cos(a), std::sin(a)}, &hit[i]);
    if (std::isfinite(t) && spec_.range_noise_m() > 0) t += noise(rng_);
    if (!std::isfinite(t) || t > max_range || t <= 0) {
      // Nothing within range: +inf (REP 117). Noise can only push a real
      // echo below zero, which no LiDAR reports: unknown, NaN.
      out.ranges_m[i] =
          std::isfinite(t) && t <= 0 ? std::nanf("") : std::numeric_limits<float>::infinity();
      out.intensities[i] = 0;
      hit[i] = 0;
      continue;
    }
    out.ranges_m[i] = static_cast<float>(t);
    out.intensities[i] = static_cast<float>(std::clamp(4000.0 / (1.0 + t), 32.0, 4095.0));
  }
  if (spec_.mixed_pixel_probability() > 0) {
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i + 1 < n; ++i) {
      const float a = out.ranges_m[i], b = out.ranges_m[i + 1];
      if (std::isfinite(a) && std::isfinite(b) && std::abs(a - b) > 0.1f &&
          u(rng_) < spec_.mixed_pixel_probability()) {
        // The spot straddles both surfaces: somewhere in between, on neither.
        const double w = u(rng_);
        out.ranges_m[i] = static_cast<float>(w * a + (1 - w) * b);
        hit[i] = 0;
      }
    }
  }
  std::map<uint32_t, int>& points = out.hits;
  for (uint32_t id : hit) {
    if (id != 0) ++points[id];
  }
  const double c = std::cos(-out.robot.yaw), s = std::sin(-out.robot.yaw);
  for (const Walker& w : world.people()) {
    const auto it = points.find(w.id());
    if (it == points.end() || it->second < spec_.min_ground_truth_points()) continue;
    const Vec2 d = w.position() - origin;
    out.ground_truth.push_back(
        {static_cast<int64_t>(w.id()), c * d.x - s * d.y, s * d.x + c * d.y});
  }
  return out;
}

LaserScan ToLaserScan(const SimScan& scan, uint64_t sequence, double max_range_m) {
  LaserScan s;
  s.sequence = sequence;
  s.acquisition_time = absl::UnixEpoch() + absl::Seconds(scan.time_s);
  const int n = static_cast<int>(scan.ranges_m.size());
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / n;
  s.range_min_m = 0;
  s.range_max_m = max_range_m;
  s.ranges_m = scan.ranges_m;
  s.intensities = scan.intensities;
  return s;
}

}  // namespace legd::sim
