#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "legd/v1/scenario.pb.h"
#include "sim/geometry.h"

namespace legd::sim {

class World;

// One simulated person: a centre that moves (along a scripted path or as a
// random walker) and two legs placed by the gait model.
class Walker {
 public:
  Walker(const v1::PersonSpec& spec, uint32_t seed);

  // Moves the centre by `dt_s`; random walkers ask `world` for clearance.
  void Advance(double dt_s, const World& world);

  uint32_t id() const { return id_; }
  Vec2 position() const { return position_; }
  double heading() const { return heading_; }
  double speed() const { return moving_ ? speed_ : 0.0; }
  // Leg centres from the gait: the stance foot stays put in the world while
  // the swing foot moves forward at twice the walking speed.
  void Legs(Vec2* left, Vec2* right) const;
  double leg_radius() const { return leg_radius_; }
  double skirt_radius() const { return skirt_radius_; }

 private:
  void AdvancePath(double dt_s);
  // Along the scripted path by this distance (the gait's phase with it).
  void WalkPath(double distance_m);
  void AdvanceRandom(double dt_s, const World& world);

  uint32_t id_;
  double speed_;
  double step_length_, leg_radius_, hip_width_, skirt_radius_;
  Vec2 position_;
  double heading_ = 0;
  bool moving_ = true;
  double travelled_ = 0;  // along the ground, drives the gait phase
  // Scripted path.
  std::vector<Vec2> waypoints_;
  bool loop_ = true;
  size_t next_ = 1;
  // Random walk.
  bool random_ = false;
  Vec2 area_min_, area_max_;
  double turn_rate_hz_ = 0.25, clearance_ = 0.4;
  std::mt19937 rng_;
};

}  // namespace legd::sim
