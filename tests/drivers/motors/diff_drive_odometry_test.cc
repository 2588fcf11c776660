#include "drivers/motors/diff_drive_odometry.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::motors {
namespace {

TEST(DiffDriveOdometryTest, StraightTurnOnTheSpotAndAQuarterCircle) {
  DiffDriveOdometry o(0.4);
  o.Update(5, 5);  // the origin: whatever the encoders read at start
  o.Update(6, 6);
  EXPECT_NEAR(o.x(), 1, 1e-12);
  EXPECT_NEAR(o.y(), 0, 1e-12);
  // On the spot: ±0.1π m on a 0.4 m track is π/2.
  o.Update(6 - 0.1 * M_PI, 6 + 0.1 * M_PI);
  EXPECT_NEAR(o.yaw(), M_PI / 2, 1e-12);
  EXPECT_NEAR(o.x(), 1, 1e-12);
  // A quarter circle of radius 1 m to the left, in small steps.
  DiffDriveOdometry q(0.4);
  q.Update(0, 0);
  for (int i = 1; i <= 1000; ++i) {
    const double a = M_PI / 2 * i / 1000;
    q.Update(a * 0.8, a * 1.2);
  }
  EXPECT_NEAR(q.x(), 1, 1e-6);
  EXPECT_NEAR(q.y(), 1, 1e-6);
  EXPECT_NEAR(q.yaw(), M_PI / 2, 1e-9);
}

}  // namespace
}  // namespace legd::motors
