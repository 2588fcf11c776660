#pragma once

#include <optional>

#include "legd/v1/following.pb.h"
#include "server/following/follow_target.h"
#include "server/following/limit_reason.h"

namespace legd::following {

// The second stage of FollowingController: the model's command held to the
// acceleration limits, then to the speed and turn-rate limits (the speed
// clamp last: a speed limit below the current speed holds at once, the
// safe side). Reports which limits changed the command. Pure.
class VelocityLimiter {
 public:
  struct Config {
    double max_linear_mps = 1.5;
    double max_reverse_mps = 0.3;
    double max_linear_accel_mps2 = 1.5;
    double max_angular_radps = 1.5;
    double max_angular_accel_radps2 = 4.0;
    static Config From(const v1::FollowingControllerConfig& c);
  };
  struct Result {
    BaseVelocity velocity;
    LimiterOutcome limited;
  };
  explicit VelocityLimiter(const Config& config) : cfg_(config) {}

  // `want` from `now` over `dt_s`. A target's own cap (an unseen one's)
  // holds forwards and backwards; a NaN cap fails closed (no travel).
  Result Limit(const BaseVelocity& now, const BaseVelocity& want, double dt_s,
               const std::optional<FollowTarget>& target) const;

 private:
  Config cfg_;
};

}  // namespace legd::following
