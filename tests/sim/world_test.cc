// The ray-caster against analytic cases, the gait, the robot's kinematics
// and determinism by seed.

#include "sim/world.h"

#include <cmath>
#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "server/perception/scan_segmenter.h"
#include "sim/lidar_simulator.h"
#include "sim/scenario_loader.h"
#include "sim/sim_session.h"
#include "tests/sim/scenario_text.h"

namespace legd::sim {
namespace {

using testing::ScenarioFromText;

TEST(GeometryTest, RayAgainstCircleAndSegment) {
  EXPECT_DOUBLE_EQ(RayCircle({0, 0}, {1, 0}, {3, 0}, 0.5), 2.5);
  EXPECT_TRUE(std::isinf(RayCircle({0, 0}, {1, 0}, {3, 1}, 0.5)));   // passes beside
  EXPECT_TRUE(std::isinf(RayCircle({0, 0}, {1, 0}, {-3, 0}, 0.5)));  // behind
  // Tangent-ish: offset 0.3 from a 0.5 circle at 4 m: 4 - sqrt(0.25 - 0.09).
  EXPECT_NEAR(RayCircle({0, 0}, {1, 0}, {4, 0.3}, 0.5), 4 - 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(RaySegment({0, 0}, {1, 0}, {2, -1}, {2, 1}), 2.0);
  EXPECT_TRUE(std::isinf(RaySegment({0, 0}, {1, 0}, {2, 0.1}, {2, 1})));
  const double d = 1 / std::sqrt(2.0);
  EXPECT_NEAR(RaySegment({0, 0}, {d, d}, {0, 3}, {3, 0}), 1.5 * std::sqrt(2.0), 1e-12);
}

TEST(LidarSimulatorTest, RangesToAWallAndACircleAndOcclusion) {
  // A wall at x = 5 and two circles on the +y axis, the nearer hiding the other.
  const auto sc = ScenarioFromText(
      "walls { from { x_m: 5 y_m: -10 } to { x_m: 5 y_m: 10 } } "
      "circles { center { x_m: 0 y_m: 2 } radius_m: 0.2 } "
      "circles { center { x_m: 0 y_m: 4 } radius_m: 0.5 } "
      "lidar { samples_per_scan: 360 range_noise_m: 0 }");
  World w(sc, 1);
  LidarSimulator lidar(sc.lidar(), 1);
  const SimScan s = lidar.Scan(w);
  ASSERT_EQ(s.ranges_m.size(), 360u);
  // Beam i at -180 + i degrees: 180 is straight ahead (+x), 270 is +y.
  EXPECT_NEAR(s.ranges_m[180], 5.0, 1e-5);
  EXPECT_NEAR(s.ranges_m[180 + 30], 5.0 / std::cos(30 * M_PI / 180), 1e-4);
  EXPECT_NEAR(s.ranges_m[270], 1.8, 1e-5);  // the near circle, not the far one at 3.5
  // 6 degrees off +y the near circle (5.7 degrees wide) is missed and the far
  // one (7.2 degrees) hit.
  const double a = 6 * M_PI / 180;
  const double far =
      RayCircle({0, 0}, {std::cos(M_PI / 2 + a), std::sin(M_PI / 2 + a)}, {0, 4}, 0.5);
  EXPECT_NEAR(s.ranges_m[276], far, 1e-4);
  EXPECT_GT(far, 3.4);
  // Behind (-x) there is nothing within range: +inf, free space.
  EXPECT_EQ(s.ranges_m[0], INFINITY);
}

TEST(LidarSimulatorTest, GroundTruthIsInTheSensorFrameAndNeedsVisiblePoints) {
  // The robot at (1, 1) facing +y; a person at (1, 4) is 3 m straight ahead.
  const auto sc = ScenarioFromText(
      "robot { start { x_m: 1 y_m: 1 } heading_rad: 1.5707963267948966 } "
      "people { id: 7 speed_mps: 0 skirt_radius_m: 0.4 path { waypoints { x_m: 1 y_m: 4 } "
      "waypoints { x_m: 2 y_m: 4 } } } "
      "people { id: 8 speed_mps: 0 path { waypoints { x_m: 1 y_m: 7 } waypoints { x_m: 2 y_m: 7 } "
      "} } "
      "lidar { samples_per_scan: 1440 range_noise_m: 0 }");
  World w(sc, 1);
  LidarSimulator lidar(sc.lidar(), 1);
  const SimScan s = lidar.Scan(w);
  ASSERT_EQ(s.ground_truth.size(), 1u) << "person 8 stands right behind person 7 (in a wide coat)";
  EXPECT_EQ(s.ground_truth[0].id, 7);
  EXPECT_NEAR(s.ground_truth[0].x, 3.0, 1e-9);
  EXPECT_NEAR(s.ground_truth[0].y, 0.0, 1e-9);
}

TEST(WalkerTest, TheStanceFootStaysOnTheGroundAndLegsAlternate) {
  const auto sc = ScenarioFromText(
      "people { id: 1 speed_mps: 1.0 gait { step_length_m: 0.6 hip_width_m: 0.2 } "
      "path { waypoints { x_m: 0 y_m: 5 } waypoints { x_m: 100 y_m: 5 } loop: false } }");
  World w(sc, 1);
  Vec2 l0, r0, l1, r1;
  w.people()[0].Legs(&l0, &r0);
  EXPECT_NEAR(Norm(l0 - r0), std::hypot(0.6, 0.2), 1e-9);  // one foot ahead by a step
  int left_still = 0, right_still = 0;
  for (int i = 0; i < 120; ++i) {  // 1.2 s = two steps
    w.Advance(0.01);
    w.people()[0].Legs(&l1, &r1);
    // Exactly one foot moves at a time (up to the switch instant).
    const double dl = Norm(l1 - l0), dr = Norm(r1 - r0);
    left_still += dl < 1e-9;
    right_still += dr < 1e-9;
    EXPECT_TRUE(dl < 1e-9 || dr < 1e-9 || std::abs(dl + dr - 0.02) < 0.021);
    if (dl > 1e-9) {
      EXPECT_NEAR(dl, 0.02, 1e-6) << "the swing foot moves at twice the walking speed";
    }
    l0 = l1;
    r0 = r1;
  }
  EXPECT_GT(left_still, 40);
  EXPECT_GT(right_still, 40);
  EXPECT_NEAR(w.people()[0].position().x, 1.2, 1e-6);
}

TEST(WalkerTest, AStartOffsetPlacesTheWalkerAlongItsPathBySeed) {
  // A 4 m x 2 m loop; offsets up to its 12 m length, drawn per seed.
  const auto sc = ScenarioFromText(
      "people { id: 1 speed_mps: 1.0 path { waypoints { x_m: 0 y_m: 0 } waypoints { x_m: 4 y_m: 0 "
      "} "
      "waypoints { x_m: 4 y_m: 2 } waypoints { x_m: 0 y_m: 2 } start_offset_max_m: 12 } }");
  std::set<std::pair<double, double>> starts;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    const World w(sc, seed);
    const Vec2 p = w.people()[0].position();
    // On the loop's outline, wherever it starts.
    const bool on_x_edge =
        (std::abs(p.y) < 1e-9 || std::abs(p.y - 2) < 1e-9) && p.x >= -1e-9 && p.x <= 4 + 1e-9;
    const bool on_y_edge =
        (std::abs(p.x) < 1e-9 || std::abs(p.x - 4) < 1e-9) && p.y >= -1e-9 && p.y <= 2 + 1e-9;
    EXPECT_TRUE(on_x_edge || on_y_edge) << p.x << ", " << p.y;
    starts.insert({p.x, p.y});
    const World again(sc, seed);
    EXPECT_EQ(again.people()[0].position().x, p.x) << "deterministic by seed";
  }
  EXPECT_GE(starts.size(), 7u) << "each seed starts elsewhere";
  // Without an offset every seed starts at the first waypoint.
  const auto plain = ScenarioFromText(
      "people { id: 1 speed_mps: 1.0 path { waypoints { x_m: 0 y_m: 0 } waypoints { x_m: 4 y_m: 0 "
      "} } }");
  EXPECT_EQ(World(plain, 5).people()[0].position().x, 0.0);
}

TEST(WalkerTest, AWalkerGivesTwoSeparableLegClustersAtTypicalRanges) {
  v1::SegmentationConfig proto;
  for (double range : {2.0, 3.5, 5.0}) {
    const auto sc = ScenarioFromText(absl::StrCat(
        "people { id: 1 speed_mps: 1.0 path { waypoints { x_m: ", range,
        " y_m: -3 } waypoints { x_m: ", range, " y_m: 3 } } } lidar { samples_per_scan: 1440 }"));
    SimSession session(sc, 3);
    int two = 0, scans = 0;
    for (int i = 0; i < 40; ++i) {  // 2 s of walking across the beams
      const SimScan s = session.Next();
      const auto scan = ToLaserScan(s, i, 30);
      const auto clusters = perception::SegmentScan(scan, proto);
      int near_person = 0;
      for (const auto& c : clusters) {
        const double cx = c.mean_x, cy = c.mean_y;
        if (std::hypot(cx - s.ground_truth[0].x, cy - s.ground_truth[0].y) < 0.6) ++near_person;
      }
      two += near_person == 2;
      ++scans;
    }
    // Walking across the view, the legs are apart most of the time (they
    // line up for the sensor twice per stride).
    EXPECT_GE(two, scans * 6 / 10) << "at " << range << " m";
  }
}

TEST(WorldTest, TheRobotFollowsItsWheels) {
  const auto sc = ScenarioFromText("robot { track_width_m: 0.5 }");
  World w(sc, 1);
  w.SetWheelSpeeds(0.5, 0.5);
  w.Advance(2.0);
  EXPECT_NEAR(w.robot().x, 1.0, 1e-9);
  EXPECT_NEAR(w.robot().y, 0.0, 1e-9);
  w.SetWheelSpeeds(-0.25, 0.25);  // on the spot: omega = 0.5 / 0.5 = 1 rad/s
  w.Advance(M_PI / 2);
  EXPECT_NEAR(w.robot().yaw, M_PI / 2, 1e-6);
  EXPECT_NEAR(w.robot().x, 1.0, 1e-9);
}

TEST(SimSessionTest, DeterministicBySeed) {
  for (const auto& name : BuiltInScenarioNames()) {
    auto sc = LoadScenario(name);
    ASSERT_TRUE(sc.ok()) << name << ": " << sc.status();
    SimSession a(*sc, 7), b(*sc, 7), c(*sc, 8);
    bool differs = false;
    for (int i = 0; i < 100; ++i) {
      const SimScan sa = a.Next(), sb = b.Next(), scc = c.Next();
      ASSERT_EQ(sa.ranges_m.size(), sb.ranges_m.size());
      for (size_t k = 0; k < sa.ranges_m.size(); ++k) {
        ASSERT_TRUE(sa.ranges_m[k] == sb.ranges_m[k] ||
                    (std::isnan(sa.ranges_m[k]) && std::isnan(sb.ranges_m[k])))
            << name << " scan " << i << " beam " << k;
        differs |= !(sa.ranges_m[k] == scc.ranges_m[k] ||
                     (std::isnan(sa.ranges_m[k]) && std::isnan(scc.ranges_m[k])));
      }
      ASSERT_EQ(sa.ground_truth.size(), sb.ground_truth.size());
    }
    EXPECT_TRUE(differs) << name << ": another seed gives another run";
  }
}

}  // namespace
}  // namespace legd::sim
