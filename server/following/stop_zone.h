#pragma once

#include <optional>

#include "legd/v1/following.pb.h"
#include "server/following/detour_planner.h"
#include "server/following/follow_target.h"
#include "server/following/limit_reason.h"
#include "server/following/surroundings.h"

namespace legd::following {

// The last stage of FollowingController, after the velocity limiter: motion
// only as far as the band the footprint sweeps is free. Forwards, a blocked
// arc is slowed on or, with a target and detours on, steered round
// (DetourPlanner); the target's own legs never slow the robot but it never
// drives into them; backwards, only into space a scan saw free behind. It
// keeps one thing between steps: a turn in place chosen as a detour, carried
// on while the way forward stays blocked. Pure.
class StopZone {
 public:
  struct Config {
    double max_linear_mps = 1.5;
    double max_reverse_mps = 0.3;
    double max_angular_radps = 1.5;
    bool detour = true;
    double turn_done_rad = 0.05;   // DetourConfig.turn_done_rad
    double turn_gain_per_s = 3.0;  // DetourConfig.turn_gain_per_s
    static Config From(const v1::FollowingControllerConfig& c);
  };
  struct Result {
    BaseVelocity velocity;
    // kNone (the zone did not limit), kSlowDown, kObstacle or kDetour.
    LimitReason reason = LimitReason::kNone;
  };
  explicit StopZone(const Config& config) : cfg_(config) {}
  // New limits from the next step on; a turn in place under way carries on.
  void set_config(const Config& config) { cfg_ = config; }

  // At the start of a step: the robot turned `turned_rad` since the last.
  // A turn in place under way ends once it is done, passed, or there is no
  // target or no detours.
  void BeginStep(double turned_rad, bool has_target);
  // `limited`: the velocity limiter's command.
  Result Apply(const BaseVelocity& limited, const std::optional<FollowTarget>& target,
               Surroundings& around, const DetourPlanner& planner);
  // Forget a turn in place (a stop).
  void Reset() { turn_left_rad_ = 0; }

 private:
  Result Forward(const BaseVelocity& limited, const std::optional<FollowTarget>& target,
                 Surroundings& around, const DetourPlanner& planner, bool* turning);
  Result Backward(const BaseVelocity& limited, Surroundings& around) const;

  Config cfg_;
  double turn_left_rad_ = 0;  // of a turn in place chosen as a detour
};

}  // namespace legd::following
