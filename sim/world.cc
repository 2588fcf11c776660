#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legd::sim {
namespace {

Vec2 FromProto(const v1::Point2& p) { return {p.x_m(), p.y_m()}; }
constexpr double kRobotRadiusM = 0.3;

}  // namespace

World::World(const v1::Scenario& scenario, uint32_t seed)
    : scenario_(scenario), track_width_(scenario.robot().track_width_m()) {
  for (const auto& w : scenario_.walls())
    segments_.push_back({FromProto(w.from()), FromProto(w.to())});
  for (const auto& p : scenario_.polygons()) {
    const int n = p.vertices_size();
    for (int i = 0; i < n; ++i) {
      segments_.push_back({FromProto(p.vertices(i)), FromProto(p.vertices((i + 1) % n))});
    }
  }
  for (const auto& c : scenario_.circles())
    circles_.push_back({FromProto(c.center()), c.radius_m()});
  // Each person draws from its own stream, so adding a person does not
  // change how the others walk.
  std::seed_seq seq{seed};
  std::vector<uint32_t> seeds(scenario_.people_size());
  seq.generate(seeds.begin(), seeds.end());
  for (int i = 0; i < scenario_.people_size(); ++i)
    people_.emplace_back(scenario_.people(i), seeds[i]);
  robot_ = {scenario_.robot().start().x_m(), scenario_.robot().start().y_m(),
            scenario_.robot().heading_rad()};
}

void World::SetWheelSpeeds(double left_mps, double right_mps) {
  left_mps_ = left_mps;
  right_mps_ = right_mps;
}

void World::Advance(double dt_s) {
  while (dt_s > 1e-12) {
    const double h = std::min(dt_s, 0.01);
    Step(h);
    dt_s -= h;
  }
}

void World::AdvanceTo(double time_s) {
  if (time_s > time_) Advance(time_s - time_);
}

void World::Step(double dt_s) {
  for (Walker& w : people_) w.Advance(dt_s, *this);
  // Differential drive: v along the heading, omega about the base origin.
  const double v = (left_mps_ + right_mps_) / 2;
  const double omega = (right_mps_ - left_mps_) / track_width_;
  const double mid = robot_.yaw + omega * dt_s / 2;
  robot_.x += v * std::cos(mid) * dt_s;
  robot_.y += v * std::sin(mid) * dt_s;
  robot_.yaw = std::remainder(robot_.yaw + omega * dt_s, 2 * M_PI);
  time_ += dt_s;
}

double World::CastRay(Vec2 origin, Vec2 dir, uint32_t* person_id) const {
  double best = std::numeric_limits<double>::infinity();
  *person_id = 0;
  for (const Segment& s : segments_) best = std::min(best, RaySegment(origin, dir, s.a, s.b));
  for (const Circle& c : circles_) best = std::min(best, RayCircle(origin, dir, c.c, c.r));
  for (const Walker& w : people_) {
    double t;
    if (w.skirt_radius() > 0) {
      t = RayCircle(origin, dir, w.position(), w.skirt_radius());
    } else {
      Vec2 l, r;
      w.Legs(&l, &r);
      t = std::min(RayCircle(origin, dir, l, w.leg_radius()),
                   RayCircle(origin, dir, r, w.leg_radius()));
    }
    if (t < best) {
      best = t;
      *person_id = w.id();
    }
  }
  return best;
}

bool World::Blocked(Vec2 p, double clearance, uint32_t except_person) const {
  for (const Segment& s : segments_) {
    if (PointSegmentDistance(p, s.a, s.b) < clearance) return true;
  }
  for (const Circle& c : circles_) {
    if (Norm(p - c.c) < c.r + clearance) return true;
  }
  if (Norm(p - Vec2{robot_.x, robot_.y}) < kRobotRadiusM + clearance) return true;
  for (const Walker& w : people_) {
    if (w.id() != except_person && Norm(p - w.position()) < 0.3 + clearance / 2) return true;
  }
  return false;
}

}  // namespace legd::sim
