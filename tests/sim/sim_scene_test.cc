// Simulated LiDARs at mounting poses on the robot, alone and sharing one
// world (a robot with a front and a back LiDAR).

#include "sim/sim_scene.h"

#include <cmath>

#include "gtest/gtest.h"
#include "sim/scenario_loader.h"
#include "tests/sim/scenario_text.h"

namespace legd::sim {
namespace {

using testing::ScenarioFromText;

// A wall 5 m ahead of the robot and 3 m behind it; 360 beams, no noise.
const char* kCorridor =
    "robot { start { x_m: 0 y_m: 0 } heading_rad: 0 } "
    "lidar { samples_per_scan: 720 scan_frequency_hz: 10 range_noise_m: 0 max_range_m: 30 } "
    "walls { from { x_m: 5 y_m: -10 } to { x_m: 5 y_m: 10 } } "
    "walls { from { x_m: -3 y_m: -10 } to { x_m: -3 y_m: 10 } }";

// The range of the beam nearest `bearing` (sensor frame, -π + i·2π/N).
double RangeAt(const std::vector<float>& ranges, double bearing) {
  const int n = static_cast<int>(ranges.size());
  const int i = static_cast<int>(std::lround((bearing + M_PI) / (2 * M_PI) * n)) % n;
  return ranges[i];
}

TEST(SimSceneTest, AMountedLidarScansFromItsMount) {
  const v1::Scenario sc = ScenarioFromText(kCorridor);
  auto world = std::make_shared<SharedWorld>(sc, 1);
  // 0.3 m ahead of the base looking back.
  SimScene back(world, sc.lidar(), Rigid2{0.3, 0, M_PI});
  std::vector<float> ranges, amplitudes;
  back.Render(0, 7, 0, &ranges, &amplitudes);
  // Its own straight ahead is the robot's back: the wall at x = -3 is 3.3 m off.
  EXPECT_NEAR(RangeAt(ranges, 0), 3.3, 1e-3);
  EXPECT_NEAR(RangeAt(ranges, M_PI - 1e-9), 4.7, 1e-3);
  const auto truth = back.TruthFor(7);
  ASSERT_TRUE(truth.has_value());
  EXPECT_NEAR(truth->sensor.x, 0.3, 1e-12);
  EXPECT_NEAR(std::cos(truth->sensor.yaw), -1, 1e-12);
}

TEST(SimSceneTest, LidarsOfOneWorldAgreeOnWhereEveryoneIsAndWhoIsThere) {
  // One person ahead, behind a screen that hides her from the back LiDAR,
  // which sits behind the screen's edge.
  const v1::Scenario sc =
      ScenarioFromText(std::string(kCorridor) +
                       " circles { center { x_m: -0.6 y_m: 0 } radius_m: 0.25 }"
                       " people { id: 1 speed_mps: 0.5 path { waypoints { x_m: 2 y_m: 0.0 }"
                       " waypoints { x_m: 2 y_m: 3 } } }");
  auto world = std::make_shared<SharedWorld>(sc, 1);
  SimScene front(world, sc.lidar(), Rigid2{0.3, 0, 0});
  SimScene back(world, sc.lidar(), Rigid2{-0.9, 0, M_PI});
  std::vector<float> ranges, amplitudes;
  front.Render(0.1, 1, 0, &ranges, &amplitudes);
  back.Render(0.1, 1, 0, &ranges, &amplitudes);
  const auto f = front.TruthFor(1);
  const auto b = back.TruthFor(1);
  ASSERT_TRUE(f && b);
  // The back LiDAR's rays to her are blocked (alone in a world it sees
  // nobody), yet she is in its truth: the tracker both feed should report her.
  SimScene alone(std::make_shared<SharedWorld>(sc, 1), sc.lidar(), Rigid2{-0.9, 0, M_PI});
  alone.Render(0.1, 1, 0, &ranges, &amplitudes);
  ASSERT_TRUE(alone.TruthFor(1).has_value());
  EXPECT_TRUE(alone.TruthFor(1)->people.empty());
  ASSERT_EQ(f->people.size(), 1u);
  ASSERT_EQ(b->people.size(), 1u);
  double fx, fy, bx, by;
  f->sensor.Apply(f->people[0].x, f->people[0].y, &fx, &fy);
  b->sensor.Apply(b->people[0].x, b->people[0].y, &bx, &by);
  EXPECT_NEAR(fx, bx, 1e-9);
  EXPECT_NEAR(fy, by, 1e-9);
  EXPECT_NEAR(fx, 2, 0.1);
}

TEST(SimSceneTest, ASceneOfItsOwnIsTheLidarAtTheBaseOrigin) {
  const v1::Scenario sc = ScenarioFromText(kCorridor);
  SimScene own(sc, 1);
  std::vector<float> ranges, amplitudes;
  own.Render(0, 3, 0, &ranges, &amplitudes);
  EXPECT_NEAR(RangeAt(ranges, 0), 5, 1e-3);
  EXPECT_NEAR(RangeAt(ranges, M_PI - 1e-9), 3, 1e-3);
}

}  // namespace
}  // namespace legd::sim
