#pragma once

#include <limits>

namespace legd::following {

// The locked target as the controller needs it, in the robot's base frame
// (x forward from the base origin, the centre of the footprint and of turns
// in place).
struct FollowTarget {
  double x_m = 0, y_m = 0;
  // The target's own speed away along the line of sight (fixed frame),
  // times cos θ: the damper acts on the robot's speed relative to it. A
  // target walking past the robot's side neither comes nor goes.
  double forward_speed_mps = 0;
  // false: the target is predicted, not seen (the lock is OCCLUDED or
  // SEARCHING): no scan point is taken for its legs. The robot drives no
  // faster than max_linear_mps either way (0: it only turns).
  bool seen = true;
  double max_linear_mps = std::numeric_limits<double>::infinity();
};

// The base's velocity: forward speed and turn rate (counter-clockwise).
struct BaseVelocity {
  double linear_mps = 0;
  double angular_radps = 0;
};

}  // namespace legd::following
