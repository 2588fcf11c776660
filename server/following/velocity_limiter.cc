#include "server/following/velocity_limiter.h"

#include <algorithm>

namespace legd::following {

VelocityLimiter::Config VelocityLimiter::Config::From(const v1::FollowingControllerConfig& c) {
  Config l;
  l.max_linear_mps = c.max_linear_mps();
  l.max_reverse_mps = c.max_reverse_mps();
  l.max_linear_accel_mps2 = c.max_linear_accel_mps2();
  l.max_angular_radps = c.max_angular_radps();
  l.max_angular_accel_radps2 = c.max_angular_accel_radps2();
  return l;
}

VelocityLimiter::Result VelocityLimiter::Limit(const BaseVelocity& now, const BaseVelocity& want,
                                               double dt_s,
                                               const std::optional<FollowTarget>& target) const {
  Result r;
  const double dv_max = cfg_.max_linear_accel_mps2 * dt_s;
  const double dw_max = cfg_.max_angular_accel_radps2 * dt_s;
  const double v = std::clamp(want.linear_mps, now.linear_mps - dv_max, now.linear_mps + dv_max);
  const double w =
      std::clamp(want.angular_radps, now.angular_radps - dw_max, now.angular_radps + dw_max);
  r.limited.accel = v != want.linear_mps;
  r.limited.turn_accel = w != want.angular_radps;
  // `>= 0` is false for NaN.
  const double cap_mps = !target                       ? cfg_.max_linear_mps
                         : target->max_linear_mps >= 0 ? target->max_linear_mps
                                                       : 0.0;
  r.velocity.linear_mps = std::clamp(v, -std::min(cfg_.max_reverse_mps, cap_mps),
                                     std::min(cfg_.max_linear_mps, cap_mps));
  r.velocity.angular_radps = std::clamp(w, -cfg_.max_angular_radps, cfg_.max_angular_radps);
  r.limited.speed = r.velocity.linear_mps != v;
  r.limited.turn_rate = r.velocity.angular_radps != w;
  return r;
}

}  // namespace legd::following
