#pragma once

#include "legd/v1/following.pb.h"
#include "server/following/follow_target.h"

namespace legd::following {

// The first stage of FollowingController: the paper's dynamic model (Eq. 9)
// as a spring-damper. A pulling force F_k = k (d - L_s) along the bearing
// θ and a turning torque towards it; the damper acts on the robot's speed
// relative to the target's, so the robot settles at L_s behind a walking
// target instead of lagging. Gives the velocity the model wants after one
// step, before any limit. Pure.
class SpringDamper {
 public:
  struct Config {
    double safe_distance_m = 1.0;  // L_s
    double mass_kg = 30;
    double inertia_kgm2 = 3;
    double stiffness_npm = 90;
    double damping_nspm = 104;
    double turn_stiffness_nm = 30;
    double turn_damping_nms = 18;
    static Config From(const v1::FollowingControllerConfig& c);
  };
  explicit SpringDamper(const Config& config) : cfg_(config) {}

  // From the robot's velocity `now`, `dt_s` of the model's acceleration
  // towards `target`, steering along `bearing_rad` (the target's own
  // bearing, or the way round what blocks it: DetourPlanner::Bearing).
  BaseVelocity Step(const BaseVelocity& now, const FollowTarget& target, double bearing_rad,
                    double dt_s) const;

 private:
  Config cfg_;
};

}  // namespace legd::following
