// A robot with a front and a back LiDAR: people in one frame whatever LiDAR
// saw them, and one track for a person who walks from one's view into the
// other's.

#include "server/pipeline/sensor_rig.h"

#include <cmath>
#include <map>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/pipeline/perception_pipeline.h"
#include "sim/scenario_loader.h"
#include "sim/sim_scene.h"

namespace legd::pipeline {
namespace {

const Rigid2 kFront{0.3, 0, 0};
const Rigid2 kBack{-0.3, 0, M_PI};

SensorRig FrontAndBack() {
  return SensorRig({{"front", "laser_front", kFront, true}, {"back", "laser_back", kBack, true}},
                   "base_link");
}

TEST(SensorRigTest, WithOneLidarPeopleStayInItsFrame) {
  const SensorRig rig({{"", "laser", kFront, true}}, "base_link");
  EXPECT_EQ(rig.reference().frame_id, "laser");
  EXPECT_FALSE(rig.FixedPose(0, std::nullopt).has_value()) << "its own frame is the fixed one";
  std::vector<tracking::TrackedPerson> people(1);
  people[0].sensor_x = 2;
  const auto pose = rig.ToReference(0, Rigid2{1, 2, 0.5}, &people);
  EXPECT_EQ(people[0].sensor_x, 2);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->x, 1);
}

TEST(SensorRigTest, WithSeveralPeopleAreOnTheBase) {
  const SensorRig rig = FrontAndBack();
  EXPECT_EQ(rig.reference().frame_id, "base_link");
  // Without odometry the base is the fixed frame: each LiDAR at its mount.
  const auto fixed = rig.FixedPose(1, std::nullopt);
  ASSERT_TRUE(fixed.has_value());
  EXPECT_EQ(fixed->x, -0.3);
  // 2 m ahead of the back LiDAR is 2.3 m behind the base.
  std::vector<tracking::TrackedPerson> people(1);
  people[0].sensor_x = 2;
  people[0].sensor_y = 0.5;
  const Rigid2 back_in_odom = Rigid2{10, 0, M_PI / 2} * kBack;  // the base at (10, 0) facing +y
  const auto base = rig.ToReference(1, back_in_odom, &people);
  EXPECT_NEAR(people[0].sensor_x, -2.3, 1e-12);
  EXPECT_NEAR(people[0].sensor_y, -0.5, 1e-12);
  ASSERT_TRUE(base.has_value());
  EXPECT_NEAR(base->x, 10, 1e-12);
  EXPECT_NEAR(base->y, 0, 1e-12);
  EXPECT_NEAR(std::remainder(base->yaw - M_PI / 2, 2 * M_PI), 0, 1e-12);
}

// The beams of a 360° simulated scan within ±135° of the LiDAR's axis, as a
// SICK TiM or a Hokuyo UST sees them.
LaserScan Fov270(const std::vector<float>& ranges, double time_s, uint64_t sequence) {
  const int n = static_cast<int>(ranges.size());
  const double inc = 2 * M_PI / n;
  LaserScan s;
  s.sequence = sequence;
  s.acquisition_time = absl::UnixEpoch() + absl::Seconds(time_s);
  s.range_min_m = 0.05;
  s.range_max_m = 30;
  s.angle_increment_rad = inc;
  int first = -1;
  for (int i = 0; i < n; ++i) {
    const double a = -M_PI + i * inc;
    if (std::abs(a) > 0.75 * M_PI) continue;
    if (first < 0) first = i;
    s.ranges_m.push_back(ranges[i]);
  }
  s.angle_min_rad = -M_PI + first * inc;
  return s;
}

TEST(SensorRigTest, APersonWalkingFromTheFrontLidarsViewIntoTheBacksKeepsOneTrack) {
  // The robot stands; a person walks past its left side from 4 m ahead to
  // 4 m behind: first only the front LiDAR sees her, then both, then only
  // the back one.
  auto scenario = sim::ParseScenario(
      "name: \"pass\" robot { start { x_m: 0 y_m: 0 } heading_rad: 0 } "
      "lidar { samples_per_scan: 900 scan_frequency_hz: 20 range_noise_m: 0.008 max_range_m: 30 } "
      "walls { from { x_m: -7 y_m: -4 } to { x_m: 7 y_m: -4 } } "
      "walls { from { x_m: 7 y_m: 4 } to { x_m: -7 y_m: 4 } } "
      "people { id: 1 speed_mps: 0.9 path { waypoints { x_m: 4.5 y_m: 1.2 } waypoints { x_m: -4.5 "
      "y_m: 1.2 } } }",
      "<test>");
  ASSERT_TRUE(scenario.ok()) << scenario.status();
  auto world = std::make_shared<sim::SharedWorld>(*scenario, 3);
  sim::SimScene front(world, scenario->lidar(), kFront);
  sim::SimScene back(world, scenario->lidar(), kBack);
  const SensorRig rig = FrontAndBack();
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  auto classifier = model_store::LoadLegClassifier(config.perception().classifier());
  ASSERT_TRUE(classifier.ok()) << classifier.status();
  PerceptionPipeline pipeline(config.perception(), config.tracker(), std::move(*classifier));

  std::map<uint64_t, int> scans_of_id;  // tracks within 0.5 m of her, by id
  int seen_front_only = 0, seen_back_only = 0;
  std::vector<float> ranges, amplitudes;
  for (int k = 0; k < 2 * 20 * 10; ++k) {  // 10 s, the two LiDARs taking turns
    const size_t lidar = k % 2;
    const double t = 0.025 * k;
    sim::SimScene& scene = lidar == 0 ? front : back;
    scene.Render(t, static_cast<uint16_t>(k), 0, &ranges, &amplitudes);
    const LaserScan scan = Fov270(ranges, t, k);
    PipelineOutput out = pipeline.Process(scan, rig.FixedPose(lidar, std::nullopt));
    rig.ToReference(lidar, rig.FixedPose(lidar, std::nullopt), &out.people);
    double x, y;
    {
      legd::MutexLock l(&world->mu());
      const auto& p = world->world().people()[0].position();
      x = p.x;
      y = p.y;
    }
    if (t < 1.0 || x < -4.2) continue;  // the tracker's start-up; the walk's end
    // Where she is seen from: in the front LiDAR's view (±135°) or the back's.
    const auto in_view = [&](const Rigid2& m) {
      double sx, sy;
      m.Inverse().Apply(x, y, &sx, &sy);
      return std::abs(std::atan2(sy, sx)) < 0.75 * M_PI - 0.1;
    };
    seen_front_only += in_view(kFront) && !in_view(kBack);
    seen_back_only += in_view(kBack) && !in_view(kFront);
    for (const auto& p : out.people) {
      if (std::hypot(p.sensor_x - x, p.sensor_y - y) < 0.5) ++scans_of_id[p.id];
    }
  }
  EXPECT_GT(seen_front_only, 100);
  EXPECT_GT(seen_back_only, 100);
  ASSERT_FALSE(scans_of_id.empty()) << "she was never tracked";
  // One track for all of the walk (at most a few scans of another id on the way).
  int most = 0, total = 0;
  for (const auto& [id, n] : scans_of_id) {
    most = std::max(most, n);
    total += n;
  }
  EXPECT_GE(most, total - 5) << "tracks near her: " << scans_of_id.size();
  EXPECT_GT(most, 250) << "tracked for most of the walk (of ~345 scans)";
}

}  // namespace
}  // namespace legd::pipeline
