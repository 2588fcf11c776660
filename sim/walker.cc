#include "sim/walker.h"

#include <cmath>

#include "sim/world.h"

namespace legd::sim {
namespace {

Vec2 FromProto(const v1::Point2& p) { return {p.x_m(), p.y_m()}; }

}  // namespace

Walker::Walker(const v1::PersonSpec& spec, uint32_t seed)
    : id_(spec.id()),
      speed_(spec.speed_mps()),
      step_length_(spec.gait().step_length_m()),
      leg_radius_(spec.gait().leg_radius_m()),
      hip_width_(spec.gait().hip_width_m()),
      skirt_radius_(spec.skirt_radius_m()),
      rng_(seed) {
  if (spec.has_path()) {
    for (const auto& w : spec.path().waypoints()) waypoints_.push_back(FromProto(w));
    loop_ = spec.path().loop();
    position_ = waypoints_.front();
    const Vec2 d = waypoints_[1] - waypoints_[0];
    heading_ = std::atan2(d.y, d.x);
    if (const double max = spec.path().start_offset_max_m(); max > 0) {
      WalkPath(std::uniform_real_distribution<double>(0, max)(rng_));
    }
  } else {
    random_ = true;
    const auto& r = spec.random_walk();
    position_ = FromProto(r.start());
    area_min_ = FromProto(r.area_min());
    area_max_ = FromProto(r.area_max());
    turn_rate_hz_ = 1.0 / r.turn_interval_s();
    clearance_ = r.clearance_m();
    heading_ = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng_);
  }
}

void Walker::Advance(double dt_s, const World& world) {
  if (random_) {
    AdvanceRandom(dt_s, world);
  } else {
    AdvancePath(dt_s);
  }
}

void Walker::AdvancePath(double dt_s) { WalkPath(speed_ * dt_s); }

void Walker::WalkPath(double distance_m) {
  double left = distance_m;
  while (left > 0 && moving_) {
    const Vec2 target = waypoints_[next_];
    const Vec2 d = target - position_;
    const double dist = Norm(d);
    if (dist > 1e-9) heading_ = std::atan2(d.y, d.x);
    if (dist > left) {
      position_ = position_ + (left / dist) * d;
      travelled_ += left;
      left = 0;
    } else {
      position_ = target;
      travelled_ += dist;
      left -= dist;
      if (next_ + 1 < waypoints_.size()) {
        ++next_;
      } else if (loop_) {
        next_ = 0;
      } else {
        moving_ = false;  // stands at the last waypoint
      }
    }
  }
}

void Walker::AdvanceRandom(double dt_s, const World& world) {
  std::uniform_real_distribution<double> u(0, 1);
  if (u(rng_) < turn_rate_hz_ * dt_s)
    heading_ += std::uniform_real_distribution<double>(-2.0, 2.0)(rng_);
  const double step = speed_ * dt_s;
  // Try the current heading, then random ones; stand still this step if
  // every direction is blocked.
  for (int attempt = 0; attempt < 12; ++attempt) {
    const Vec2 next = position_ + step * Vec2{std::cos(heading_), std::sin(heading_)};
    const Vec2 ahead =
        position_ + (clearance_ + step) * Vec2{std::cos(heading_), std::sin(heading_)};
    const bool inside = next.x >= area_min_.x && next.x <= area_max_.x && next.y >= area_min_.y &&
                        next.y <= area_max_.y;
    if (inside && !world.Blocked(ahead, clearance_ * 0.5, id_) &&
        !world.Blocked(next, clearance_, id_)) {
      position_ = next;
      travelled_ += step;
      return;
    }
    heading_ = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng_);
  }
}

void Walker::Legs(Vec2* left, Vec2* right) const {
  // Phase in steps; over two steps each foot goes through one stance (moving
  // backwards relative to the body at the walking speed, i.e. fixed on the
  // ground) and one swing (forwards at the walking speed relative to it).
  const double phase = std::fmod(travelled_ / step_length_, 2.0);
  const auto offset = [&](double p) {
    return p < 1.0 ? step_length_ * (0.5 - p) : step_length_ * (p - 1.5);
  };
  const double a = offset(phase);
  const double b = offset(std::fmod(phase + 1.0, 2.0));
  const Vec2 fwd{std::cos(heading_), std::sin(heading_)};
  const Vec2 side{-fwd.y, fwd.x};
  *left = position_ + a * fwd + (hip_width_ / 2) * side;
  *right = position_ + b * fwd + (-hip_width_ / 2) * side;
}

}  // namespace legd::sim
