#pragma once

#include <optional>

#include "legd/v1/following.pb.h"
#include "server/following/follow_target.h"
#include "server/following/surroundings.h"

namespace legd::following {

// Where the robot goes when something stands between it and its place
// behind the target (docs/following.md, "Detours"): the bearing the model
// steers along, and the way round what blocks the model's arc — a free arc
// that leaves the robot nearest its place after the horizon, or a turn in
// place towards the best way out when every arc is blocked. Pure.
class DetourPlanner {
 public:
  struct Config {
    bool enabled = true;           // FollowingControllerConfig.detour
    double safe_distance_m = 1.0;  // L_s: the place is this far short of the target
    double max_linear_mps = 1.5;
    v1::DetourConfig search;
    static Config From(const v1::FollowingControllerConfig& c);
  };
  struct Detour {
    double speed_mps;
    double curvature_per_m;
    double turn_rad;  // non-zero: turn in place by this much first
  };
  explicit DetourPlanner(const Config& config) : cfg_(config) {}

  // Where the model steers: the target's bearing, or, when something stands
  // between the robot and its place, along the shortest way round it, so
  // that the model and the detours do not take turns.
  double Bearing(const FollowTarget& target, Surroundings& around) const;
  // The way round what blocks the model's arc of `model_curvature_per_m`
  // (at `v_mps`, capped to `cap_mps` on it), or nullopt to keep that arc
  // and slow down on it.
  std::optional<Detour> Choose(Surroundings& around, const FollowTarget& target,
                               double model_curvature_per_m, double v_mps, double cap_mps) const;

 private:
  // The best free arc at up to `v_mps`; the model's own arc is the one to
  // beat. `cost` gets its remaining distance.
  Detour BestArc(Surroundings& around, double model_curvature_per_m, double v_mps,
                 const FollowTarget& target, double* cost) const;
  // The best turn in place, if it beats `cost_to_beat`.
  std::optional<Detour> BestTurn(Surroundings& around, const FollowTarget& target,
                                 double cost_to_beat) const;
  // The path distance still to go to the robot's place from (x, y) in the
  // base frame.
  double Remaining(Surroundings& around, const FollowTarget& target, double x, double y) const;

  Config cfg_;
};

}  // namespace legd::following
