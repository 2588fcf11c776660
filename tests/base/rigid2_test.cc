#include "base/rigid2.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd {
namespace {

TEST(Rigid2Test, AppliesRotationThenTranslation) {
  const Rigid2 t{1.0, 2.0, M_PI / 2};
  double x, y;
  t.Apply(1.0, 0.0, &x, &y);
  EXPECT_NEAR(x, 1.0, 1e-12);
  EXPECT_NEAR(y, 3.0, 1e-12);
  t.Rotate(1.0, 0.0, &x, &y);  // a velocity: no translation
  EXPECT_NEAR(x, 0.0, 1e-12);
  EXPECT_NEAR(y, 1.0, 1e-12);
}

TEST(Rigid2Test, ComposesOuterAfterInnerAndInverts) {
  // The base at (1, 0) facing +y, the LiDAR 0.2 m ahead of it facing back:
  // the LiDAR is at (1, 0.2) facing -y.
  const Rigid2 base{1.0, 0.0, M_PI / 2}, mount{0.2, 0.0, M_PI};
  const Rigid2 sensor = base * mount;
  EXPECT_NEAR(sensor.x, 1.0, 1e-12);
  EXPECT_NEAR(sensor.y, 0.2, 1e-12);
  EXPECT_NEAR(sensor.yaw, 3 * M_PI / 2, 1e-12);
  // A point through the composition equals it through each in turn.
  double ax, ay, bx, by;
  mount.Apply(0.5, -0.3, &ax, &ay);
  base.Apply(ax, ay, &ax, &ay);
  sensor.Apply(0.5, -0.3, &bx, &by);
  EXPECT_NEAR(ax, bx, 1e-12);
  EXPECT_NEAR(ay, by, 1e-12);
  // Undone by its inverse from either side.
  for (const Rigid2& id : {sensor * sensor.Inverse(), sensor.Inverse() * sensor}) {
    EXPECT_NEAR(id.x, 0, 1e-12);
    EXPECT_NEAR(id.y, 0, 1e-12);
    EXPECT_NEAR(std::remainder(id.yaw, 2 * M_PI), 0, 1e-12);
  }
}

}  // namespace
}  // namespace legd
