#include "server/following/spring_damper.h"

#include <cmath>

namespace legd::following {

SpringDamper::Config SpringDamper::Config::From(const v1::FollowingControllerConfig& c) {
  Config m;
  m.safe_distance_m = c.safe_distance_m();
  m.mass_kg = c.mass_kg();
  m.inertia_kgm2 = c.inertia_kgm2();
  m.stiffness_npm = c.stiffness_npm();
  m.damping_nspm = c.damping_nspm();
  m.turn_stiffness_nm = c.turn_stiffness_nm();
  m.turn_damping_nms = c.turn_damping_nms();
  return m;
}

BaseVelocity SpringDamper::Step(const BaseVelocity& now, const FollowTarget& target,
                                double bearing_rad, double dt_s) const {
  const double d = std::hypot(target.x_m, target.y_m);
  const double force = cfg_.stiffness_npm * (d - cfg_.safe_distance_m);
  const double a_v = (force * std::cos(bearing_rad) -
                      cfg_.damping_nspm * (now.linear_mps - target.forward_speed_mps)) /
                     cfg_.mass_kg;
  const double a_w =
      (cfg_.turn_stiffness_nm * std::sin(bearing_rad) - cfg_.turn_damping_nms * now.angular_radps) /
      cfg_.inertia_kgm2;
  return {now.linear_mps + a_v * dt_s, now.angular_radps + a_w * dt_s};
}

}  // namespace legd::following
