#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "legd/v1/scenario.pb.h"
#include "sim/geometry.h"
#include "sim/walker.h"

namespace legd::sim {

// The simulated world: walls and polygon edges as segments, round
// obstacles, walking people and a differential-drive robot. Pure: time only
// moves through Advance, randomness only from the seed.
class World {
 public:
  World(const v1::Scenario& scenario, uint32_t seed);

  // Moves everything by dt_s (in sub-steps of at most 10 ms).
  void Advance(double dt_s);
  void AdvanceTo(double time_s);
  double time() const { return time_; }

  // Wheel speeds the motors command; the robot integrates them.
  void SetWheelSpeeds(double left_mps, double right_mps);
  Rigid2 robot() const { return robot_; }
  double track_width() const { return track_width_; }

  const std::vector<Walker>& people() const { return people_; }
  const v1::Scenario& scenario() const { return scenario_; }

  // First hit of a ray from origin along unit dir: distance (+inf for none)
  // and the id of the person hit (0 for walls and obstacles).
  double CastRay(Vec2 origin, Vec2 dir, uint32_t* person_id) const;

  // Whether p is within `clearance` of a wall, an obstacle, the robot or
  // another person than `except_person`.
  bool Blocked(Vec2 p, double clearance, uint32_t except_person) const;

 private:
  struct Segment {
    Vec2 a, b;
  };
  struct Circle {
    Vec2 c;
    double r;
  };
  void Step(double dt_s);

  const v1::Scenario scenario_;
  std::vector<Segment> segments_;
  std::vector<Circle> circles_;
  std::vector<Walker> people_;
  Rigid2 robot_;
  double track_width_;
  double left_mps_ = 0, right_mps_ = 0;
  double time_ = 0;
};

}  // namespace legd::sim
