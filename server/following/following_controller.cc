#include "server/following/following_controller.h"

#include <algorithm>

namespace legd::following {
namespace {

constexpr double kMaxStepS = 0.2;  // a longer gap is not integrated in one step

}  // namespace

FollowingController::FollowingController(const v1::FollowingControllerConfig& config,
                                         const Rigid2& sensor_on_base)
    : track_width_m_(config.track_width_m()),
      sensor_on_base_(sensor_on_base),
      model_(SpringDamper::Config::From(config)),
      limiter_(VelocityLimiter::Config::From(config)),
      surroundings_(Surroundings::Config::From(config)),
      planner_(DetourPlanner::Config::From(config)),
      stop_zone_(StopZone::Config::From(config)) {}

void FollowingController::set_config(const v1::FollowingControllerConfig& config) {
  track_width_m_ = config.track_width_m();
  model_ = SpringDamper(SpringDamper::Config::From(config));
  limiter_ = VelocityLimiter(VelocityLimiter::Config::From(config));
  surroundings_ = Surroundings::Config::From(config);
  planner_ = DetourPlanner(DetourPlanner::Config::From(config));
  stop_zone_.set_config(StopZone::Config::From(config));
}

VelocitySetpoint FollowingController::Make(absl::Time t, LimitReason reason) const {
  VelocitySetpoint s;
  s.time = t;
  s.linear_mps = velocity_.linear_mps;
  s.angular_radps = velocity_.angular_radps;
  s.left_wheel_mps = velocity_.linear_mps - velocity_.angular_radps * track_width_m_ / 2;
  s.right_wheel_mps = velocity_.linear_mps + velocity_.angular_radps * track_width_m_ / 2;
  s.limit_reason = reason;
  return s;
}

VelocitySetpoint FollowingController::Stop(absl::Time t, LimitReason reason) {
  velocity_ = {};
  stop_zone_.Reset();
  last_ = t;
  return Make(t, reason);
}

double FollowingController::FreeDistanceAhead(const LaserScan& scan,
                                              const std::optional<FollowTarget>& target) const {
  const std::vector<MountedScan> scans = {MountedScan{&scan, sensor_on_base_}};
  return Surroundings(scans, target, surroundings_).path().FreeLength(0, true);
}

VelocitySetpoint FollowingController::Update(absl::Time t,
                                             const std::optional<FollowTarget>& target,
                                             const std::vector<MountedScan>& scans) {
  const double dt = last_ ? std::clamp(absl::ToDoubleSeconds(t - *last_), 0.0, kMaxStepS) : 0.0;
  last_ = t;
  stop_zone_.BeginStep(velocity_.angular_radps * dt, target.has_value());
  Surroundings around(scans, target, surroundings_);
  const BaseVelocity want =
      target ? model_.Step(velocity_, *target, planner_.Bearing(*target, around), dt)
             : BaseVelocity{};
  const VelocityLimiter::Result limited = limiter_.Limit(velocity_, want, dt, target);
  const StopZone::Result zone = stop_zone_.Apply(limited.velocity, target, around, planner_);
  velocity_ = zone.velocity;
  return Make(t, DecideLimitReason(target.has_value(), limited.limited, zone.reason));
}

}  // namespace legd::following
