// The first stage of the following controller: Eq. 9 as a spring-damper.

#include "server/following/spring_damper.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::following {
namespace {

SpringDamper Model() {
  v1::FollowingControllerConfig c;  // defaults: L_s 1 m, k 90 N/m, m 30 kg, ...
  return SpringDamper(SpringDamper::Config::From(c));
}

TEST(SpringDamperTest, AtRestAtTheSafeDistanceItWantsNothing) {
  const BaseVelocity v = Model().Step({}, FollowTarget{1.0, 0.0, 0.0}, 0.0, 0.05);
  EXPECT_EQ(v.linear_mps, 0);
  EXPECT_EQ(v.angular_radps, 0);
}

TEST(SpringDamperTest, TheSpringPullsByTheGapOverTheMass) {
  // 2 m beyond L_s: F = 90 N/m x 2 m = 180 N on 30 kg, 6 m/s² for 0.05 s.
  const BaseVelocity v = Model().Step({}, FollowTarget{3.0, 0.0, 0.0}, 0.0, 0.05);
  EXPECT_DOUBLE_EQ(v.linear_mps, 0.3);
  EXPECT_EQ(v.angular_radps, 0);
  // Too close: it pushes back.
  EXPECT_LT(Model().Step({}, FollowTarget{0.5, 0.0, 0.0}, 0.0, 0.05).linear_mps, 0);
}

TEST(SpringDamperTest, TheDamperActsOnTheSpeedRelativeToTheTargets) {
  // At L_s behind a target walking away at 1 m/s, the robot at 1 m/s: in
  // balance. Still, it would be braked by 104 N s/m x 1 m/s.
  const BaseVelocity walking = Model().Step({1.0, 0.0}, FollowTarget{1.0, 0.0, 1.0}, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(walking.linear_mps, 1.0);
  const BaseVelocity still = Model().Step({1.0, 0.0}, FollowTarget{1.0, 0.0, 0.0}, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(still.linear_mps, 1.0 - 104.0 / 30 * 0.1);
}

TEST(SpringDamperTest, ItTurnsTowardsTheBearingItIsGivenNotTheTargets) {
  // The target straight ahead, but the bearing (a way round a post) 90°
  // left: no pull forwards, a full turning torque of 30 N m on 3 kg m².
  const BaseVelocity v = Model().Step({}, FollowTarget{3.0, 0.0, 0.0}, M_PI / 2, 0.1);
  EXPECT_NEAR(v.linear_mps, 0, 1e-12);
  EXPECT_DOUBLE_EQ(v.angular_radps, 1.0);
  // The turn damper: turning at 1 rad/s with the target dead ahead.
  const BaseVelocity damped = Model().Step({0.0, 1.0}, FollowTarget{1.0, 0.0, 0.0}, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(damped.angular_radps, 1.0 - 18.0 / 3 * 0.1);
}

TEST(SpringDamperTest, ConfigIsTakenFromTheControllersConfig) {
  v1::FollowingControllerConfig c;
  c.set_safe_distance_m(2.0);
  c.set_mass_kg(10);
  c.set_stiffness_npm(20);
  const SpringDamper model(SpringDamper::Config::From(c));
  // 1 m beyond 2 m: 20 N on 10 kg for 0.5 s.
  EXPECT_DOUBLE_EQ(model.Step({}, FollowTarget{3.0, 0.0, 0.0}, 0.0, 0.5).linear_mps, 1.0);
}

}  // namespace
}  // namespace legd::following
