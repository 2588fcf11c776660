// legd on a robot with two LiDARs (source.sensors): a SICK TiM571 looking
// ahead and a Hokuyo UST-10LX looking back, each an emulator scanning one
// shared simulated world from its mount, and the simulation itself
// rendering two mounted sensors. Each sensor is named in status, metrics
// and StreamScans; a person walking from the front LiDAR's view into the
// back one's keeps one track id.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "client/legd_client.h"
#include "drivers/hokuyo/emulator/hokuyo_emulator.h"
#include "drivers/sick/emulator/sick_emulator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/scenario_loader.h"
#include "sim/sim_scene.h"
#include "tests/testing/daemon_process.h"
#include "tests/testing/metrics_text.h"
#include "tests/testing/subprocess.h"

namespace legd {
namespace {

using ::testing::HasSubstr;

// The robot stands in a hall; one person paces past its left side, 4.5 m
// ahead to 4.5 m behind and back: once round in 15 s.
const char* kPacing =
    "name: \"pacing\" robot { start { x_m: 0 y_m: 0 } heading_rad: 0 } "
    "lidar { samples_per_scan: 1440 scan_frequency_hz: 20 range_noise_m: 0.008 max_range_m: 30 } "
    "walls { from { x_m: -8 y_m: -4 } to { x_m: 8 y_m: -4 } } "
    "walls { from { x_m: 8 y_m: 4 } to { x_m: -8 y_m: 4 } } "
    "people { id: 1 speed_mps: 1.2 path { waypoints { x_m: 4.5 y_m: 1.3 } waypoints { x_m: -4.5 "
    "y_m: 1.3 } loop: true } }";

const Rigid2 kFront{0.25, 0, 0};
const Rigid2 kBack{-0.25, 0, M_PI};

double Metric(const std::string& metrics_address, const std::string& name) {
  auto m = testing::ScrapeMetrics(metrics_address);
  if (!m.ok() || !m->count(name)) return -1;
  return m->at(name);
}

// Polls (bounded) until `name` reaches `at_least`.
double WaitForMetric(const std::string& metrics_address, const std::string& name, double at_least) {
  double v = -1;
  for (int i = 0; i < 200 && v < at_least; ++i) {
    if (i > 0) absl::SleepFor(absl::Milliseconds(50));
    v = Metric(metrics_address, name);
  }
  return v;
}

std::map<std::string, v1::ComponentStatus> Components(const std::string& grpc_address) {
  client::LegdClient client(grpc_address, absl::Seconds(5));
  std::map<std::string, v1::ComponentStatus> by_name;
  auto st = client.GetStatus();
  EXPECT_TRUE(st.ok()) << st.status();
  if (st.ok()) {
    for (const auto& c : st->components()) by_name[c.name()] = c;
  }
  return by_name;
}

// Both sensors' scans come on StreamScans, each named and in its own frame.
void ExpectScansOfBoth(const std::string& grpc_address, const std::string& front_frame,
                       const std::string& back_frame) {
  client::LegdClient client(grpc_address, absl::Seconds(5));
  std::map<std::string, std::string> frame_of;
  ASSERT_TRUE(client
                  .WatchScans(
                      v1::StreamScansRequest(),
                      [&](const v1::Scan& s) {
                        frame_of[s.sensor()] = s.frame_id();
                        return frame_of.size() < 2;
                      },
                      absl::Seconds(10))
                  .ok());
  EXPECT_EQ(frame_of["front"], front_frame);
  EXPECT_EQ(frame_of["back"], back_frame);
}

TEST(TwoLidarTest, FrontAndBackEmulatorsKeepAPersonOnOneTrackAllRoundTheRobot) {
  auto scenario = sim::ParseScenario(kPacing, "<test>");
  ASSERT_TRUE(scenario.ok()) << scenario.status();
  auto world = std::make_shared<sim::SharedWorld>(*scenario, 5);
  sick::SickEmulator::Options so;
  so.scene = std::make_shared<sim::SimScene>(world, scenario->lidar(), kFront);
  auto front = sick::SickEmulator::Start(so);
  ASSERT_TRUE(front.ok()) << front.status();
  hokuyo::HokuyoEmulator::Options ho;
  ho.scene = std::make_shared<sim::SimScene>(world, scenario->lidar(), kBack);
  auto back = hokuyo::HokuyoEmulator::Start(ho);
  ASSERT_TRUE(back.ok()) << back.status();

  const std::string dir = testing::MakeTempDir();
  const std::string cfg = dir + "/legd.textproto";
  std::ofstream(cfg)
      << "source {\n"
      << "  sensors { name: \"front\" x_m: 0.25 lidar_uri: \"sick://127.0.0.1:" << (*front)->port()
      << "\" }\n"
      << "  sensors { name: \"back\" x_m: -0.25 yaw_rad: 3.14159265 frame_id: \"rear_laser\""
      << " hokuyo { host: \"127.0.0.1\" port: " << (*back)->port() << " } }\n"
      << "}\nmotors { uri: \"none\" }\n";
  auto daemon = testing::DaemonProcess::Start(dir, {"--config=" + cfg});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  const std::string metrics = (*daemon)->metrics_address();
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected{sensor=\"front\"}", 1), 1)
      << (*daemon)->process().Stderr();
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected{sensor=\"back\"}", 1), 1);
  auto components = Components((*daemon)->grpc_address());
  EXPECT_EQ(components["source.front"].state(), v1::COMPONENT_STATE_RUNNING)
      << components["source.front"].detail();
  EXPECT_THAT(components["source.front"].detail(), HasSubstr("TiM"));
  EXPECT_EQ(components["source.back"].state(), v1::COMPONENT_STATE_RUNNING)
      << components["source.back"].detail();
  EXPECT_THAT(components["source.back"].detail(), HasSubstr("UST-10LX"));
  EXPECT_EQ(components.count("source"), 0u);
  ASSERT_NO_FATAL_FAILURE(
      ExpectScansOfBoth((*daemon)->grpc_address(), "laser_front", "rear_laser"));

  // 16 s on the base, more than her round: whenever it starts, she is at
  // both ends in it.
  client::LegdClient client((*daemon)->grpc_address(), absl::Seconds(5));
  v1::StreamTracksRequest request;
  request.set_frame(v1::FRAME_BASE);
  struct Span {
    double min_x = 1e9, max_x = -1e9;
    int frames = 0;
  };
  std::map<uint64_t, Span> on_her_line;  // tracks on her line (y ≈ 1.3), by id
  std::set<std::string> sensors;
  int frames = 0;
  ASSERT_TRUE(client
                  .WatchTracks(
                      request,
                      [&](const v1::TrackFrame& f) {
                        ++frames;
                        sensors.insert(f.sensor());
                        EXPECT_EQ(f.frame_id(), "base_link");
                        for (const auto& t : f.tracks()) {
                          if (std::abs(t.y_m() - 1.3) > 0.4 || std::abs(t.x_m()) > 5.5) continue;
                          Span& s = on_her_line[t.id()];
                          s.min_x = std::min(s.min_x, t.x_m());
                          s.max_x = std::max(s.max_x, t.x_m());
                          ++s.frames;
                        }
                        return true;
                      },
                      absl::Seconds(16))
                  .ok());
  EXPECT_EQ(sensors, (std::set<std::string>{"front", "back"}));
  ASSERT_FALSE(on_her_line.empty()) << "she was never tracked in " << frames << " track frames";
  const auto longest = std::max_element(
      on_her_line.begin(), on_her_line.end(),
      [](const auto& a, const auto& b) { return a.second.frames < b.second.frames; });
  // Seen ahead by the front LiDAR only and behind by the back one only,
  // under one id.
  EXPECT_GT(longest->second.max_x, 3.0);
  EXPECT_LT(longest->second.min_x, -3.0);
  EXPECT_GT(longest->second.frames, frames * 3 / 4) << on_her_line.size() << " tracks on her line";
  // No odometry (no motors): there is no odometry frame, and tracks asked
  // for in it say they are on the base.
  std::string odom_frame;
  request.set_frame(v1::FRAME_ODOM);
  ASSERT_TRUE(client
                  .WatchTracks(
                      request,
                      [&](const v1::TrackFrame& f) {
                        odom_frame = f.frame_id();
                        return false;
                      },
                      absl::Seconds(5))
                  .ok());
  EXPECT_EQ(odom_frame, "base_link");
  std::filesystem::remove_all(dir);
}

TEST(TwoLidarTest, TheSimulationRendersTwoMountedSensors) {
  const std::string dir = testing::MakeTempDir();
  const std::string cfg = dir + "/legd.textproto";
  std::ofstream(cfg)
      << "source {\n"
      << "  sensors { name: \"front\" x_m: 0.2 lidar_uri: \"sim://crossing?seed=3\" }\n"
      << "  sensors { name: \"back\" x_m: -0.2 yaw_rad: 3.14159265 covers_stop_zone: false"
      << " sim { scenario: \"crossing\" seed: 3 } }\n"
      << "}\n";
  auto daemon = testing::DaemonProcess::Start(dir, {"--config=" + cfg});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  const std::string metrics = (*daemon)->metrics_address();
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected{sensor=\"front\"}", 1), 1)
      << (*daemon)->process().Stderr();
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected{sensor=\"back\"}", 1), 1);
  ASSERT_NO_FATAL_FAILURE(
      ExpectScansOfBoth((*daemon)->grpc_address(), "laser_front", "laser_back"));
  // The simulation's ground truth scores the tracks both feed.
  EXPECT_GE(WaitForMetric(metrics, "legd_mot_ground_truth_total", 600), 600);
  const double gt = Metric(metrics, "legd_mot_ground_truth_total");
  const double matched = Metric(metrics, "legd_mot_matches_total");
  // Half are matched in the first seconds of crossing with one LiDAR too
  // (start-up); tracks in the wrong frame would match none.
  EXPECT_GT(matched, 0.3 * gt) << "matches " << matched << " of " << gt;
  std::cout << "matches " << matched << " of " << gt << "\n";
  auto components = Components((*daemon)->grpc_address());
  EXPECT_THAT(components["source.back"].detail(), HasSubstr("sim://crossing?seed=3"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd
