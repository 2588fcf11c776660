// Scan-only odometry on the simulation, whose true poses it is scored on.

#include "tools/train/scan_odometry.h"

#include <cmath>

#include "gtest/gtest.h"
#include "sim/lidar_simulator.h"
#include "sim/scenario_loader.h"
#include "sim/sim_session.h"

namespace legd::train {
namespace {

double Wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

struct Drift {
  double position_m = 0, yaw_rad = 0;  // the largest error over the run
  double travelled_m = 0;
};

// The robot of messy_indoor (walls, furniture, six walkers) driving arcs for
// `seconds`; the odometry's poses against the true ones, both relative to
// the first scan.
Drift DriveArcs(int samples, double seconds, ScanOdometry* odometry) {
  auto scenario = sim::LoadScenario("messy_indoor");
  EXPECT_TRUE(scenario.ok()) << scenario.status();
  scenario->mutable_lidar()->set_samples_per_scan(samples);
  sim::SimSession session(*scenario, 3);
  Drift d;
  Rigid2 first, prev;
  const int scans = static_cast<int>(seconds * scenario->lidar().scan_frequency_hz());
  for (int i = 0; i < scans; ++i) {
    // Forward, then turning left, then right: 0.3-0.45 m/s.
    const int phase = (i / 40) % 3;
    session.world().SetWheelSpeeds(phase == 1 ? 0.3 : 0.4,
                                   phase == 2 ? 0.3 : 0.4 + 0.05 * (phase == 1));
    const sim::SimScan s = session.Next();
    const Rigid2 estimate = odometry->Add(sim::ToLaserScan(s, i, scenario->lidar().max_range_m()));
    if (i == 0) first = s.robot;
    if (i > 0) d.travelled_m += std::hypot(s.robot.x - prev.x, s.robot.y - prev.y);
    prev = s.robot;
    const Rigid2 truth = first.Inverse() * s.robot;
    d.position_m = std::max(d.position_m, std::hypot(estimate.x - truth.x, estimate.y - truth.y));
    d.yaw_rad = std::max(d.yaw_rad, std::abs(Wrap(estimate.yaw - truth.yaw)));
  }
  return d;
}

TEST(ScanOdometryTest, FollowsTheRobotThroughARoomWithPeopleInIt) {
  ScanOdometry odometry;
  const Drift d = DriveArcs(900, 12, &odometry);
  EXPECT_GT(d.travelled_m, 3.5);
  EXPECT_LT(d.position_m, 0.05) << "over " << d.travelled_m << " m";
  EXPECT_LT(d.yaw_rad, 0.01);
  EXPECT_EQ(odometry.failed_matches(), 0);
  EXPECT_EQ(odometry.scans(), 240);
}

TEST(ScanOdometryTest, ThinsDenseScansAndStillFollows) {
  ScanOdometry odometry;
  const Drift d = DriveArcs(3600, 6, &odometry);
  EXPECT_LT(d.position_m, 0.05);
  EXPECT_LT(d.yaw_rad, 0.01);
}

TEST(ScanOdometryTest, AScanWithNothingToMatchKeepsTheGuess) {
  ScanOdometry odometry;
  LaserScan empty;
  empty.angle_min_rad = -M_PI;
  empty.angle_increment_rad = 2 * M_PI / 360;
  empty.range_min_m = 0.05;
  empty.range_max_m = 30;
  empty.ranges_m.assign(360, std::numeric_limits<float>::infinity());
  for (int i = 0; i < 3; ++i) {
    const Rigid2 p = odometry.Add(empty);
    EXPECT_EQ(p.x, 0);
    EXPECT_EQ(p.y, 0);
    EXPECT_EQ(p.yaw, 0);
  }
  // Never placed: the scans after the first count as failed matches.
  EXPECT_EQ(odometry.failed_matches(), 2);
}

}  // namespace
}  // namespace legd::train
