// legd with recorded sources as its LiDAR: an annotated bag, whose online
// CLEAR MOT counters on /metrics must equal what legd-eval computes for the
// same data, a real R2000 capture replayed through the packet layer, and the
// live R2000 driver against the r2000-emulator binary.

#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "base/mutex.h"
#include "base/rigid2.h"
#include "client/legd_client.h"
#include "drivers/roboclaw/packet.h"
#include "drivers/roboclaw/roboclaw_emulator.h"
#include "drivers/roboclaw/roboclaw_motors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/daemon_process.h"
#include "tests/testing/metrics_text.h"
#include "tests/testing/subprocess.h"

namespace legd {
namespace {

using ::testing::HasSubstr;

std::string Bag() {
  return legd::testing::DataDir() + "/leg_tracker_benchmarks/general_tracking_moving_1.bag";
}

using testing::ParseMetrics;

TEST(BagSourceIntegrationTest, OnlineMotCountersEqualLegdEval) {
  const std::string dir = testing::MakeTempDir();
  const std::string models = testing::SourceDir() + "/models/default.legmodel";
  const std::string cfg = dir + "/legd.textproto";
  { std::ofstream(cfg) << "perception { classifier { model_path: \"" << models << "\" } }\n"; }
  auto d = testing::DaemonProcess::Start(
      dir, {"--config=" + cfg, "--lidar=bag://" + Bag() + "?rate=40"});
  ASSERT_TRUE(d.ok()) << d.status();
  // Wait (bounded) for the end of the bag.
  client::LegdClient client((*d)->grpc_address(), absl::Seconds(5));
  bool finished = false;
  for (int i = 0; i < 600 && !finished; ++i) {
    auto st = client.GetStatus();
    ASSERT_TRUE(st.ok()) << st.status();
    for (const auto& c : st->components()) {
      ASSERT_NE(c.state(), v1::COMPONENT_STATE_FAILED) << c.detail();
      if (c.name() == "source" && c.state() == v1::COMPONENT_STATE_STOPPED) finished = true;
    }
    if (!finished) absl::SleepFor(absl::Milliseconds(100));
  }
  ASSERT_TRUE(finished) << (*d)->process().Stderr();
  auto body = testing::HttpGet("http://" + (*d)->metrics_address() + "/metrics", absl::Seconds(5));
  ASSERT_TRUE(body.ok()) << body.status();
  const auto m = ParseMetrics(*body);

  const auto r = testing::RunCommand({testing::BinaryPath("legd-eval"), "--dataset=bag://" + Bag(),
                                      "--models_dir=" + testing::SourceDir() + "/models", "--json"},
                                     dir, absl::Minutes(5));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(m.at("legd_scans_total"), j["frames"].get<double>());
  EXPECT_EQ(m.at("legd_mot_ground_truth_total"), j["gt"].get<double>());
  EXPECT_EQ(m.at("legd_mot_matches_total"), j["matches"].get<double>());
  EXPECT_EQ(m.at("legd_mot_misses_total"), j["misses"].get<double>());
  EXPECT_EQ(m.at("legd_mot_false_positives_total"), j["false_positives"].get<double>());
  EXPECT_EQ(m.at("legd_mot_id_switches_total"), j["id_switches"].get<double>());
  EXPECT_NEAR(m.at("legd_mot_match_distance_meters_total") / m.at("legd_mot_matches_total"),
              j["motp_m"].get<double>(), 1e-9);
  for (const char* stage : {"segment", "classify", "track", "publish", "follow"}) {
    EXPECT_EQ(m.at(absl::StrCat("legd_stage_latency_seconds_count{stage=\"", stage, "\"}")),
              j["frames"].get<double>())
        << stage;
  }
  EXPECT_EQ(m.at("legd_end_to_end_latency_seconds_count"), j["frames"].get<double>());

  const std::string path = dir + "/metrics.txt";
  std::ofstream(path) << *body;
  const auto lint = testing::RunCommand({"/bin/sh", "-c", "promtool check metrics < " + path}, dir);
  EXPECT_EQ(lint.exit_code, 0) << lint.out << lint.err;
  std::filesystem::remove_all(dir);
}

TEST(BagSourceIntegrationTest, BadSourcesAreConfigErrors) {
  const std::string dir = testing::MakeTempDir();
  auto r = testing::RunCommand(
      {testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
       "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0",
       "--lidar=r2000://127.0.0.1?samples_per_scan=1000"},
      dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("source.r2000"));
  EXPECT_THAT(r.err, HasSubstr("samples_per_scan"));
  r = testing::RunCommand(
      {testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
       "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0",
       "--lidar=capture:///no/such/capture.txt"},
      dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("/no/such/capture.txt"));
  const std::string junk = dir + "/junk.txt";
  std::ofstream(junk) << "5ca2zz\n";
  r = testing::RunCommand(
      {testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
       "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0", "--lidar=capture://" + junk},
      dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("junk.txt:1"));
  const std::string cfg = dir + "/missing_model.textproto";
  std::ofstream(cfg) << "perception { classifier { model_path: \"/no/such.legmodel\" } }\n";
  r = testing::RunCommand(
      {testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
       "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0", "--lidar=bag://" + Bag(),
       "--config=" + cfg},
      dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("model_path"));
  EXPECT_THAT(r.err, HasSubstr("/no/such.legmodel"));
  r = testing::RunCommand(
      {testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
       "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0", "--lidar=sim://atlantis"},
      dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no built-in scenario 'atlantis'"));
  r = testing::RunCommand({testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0",
                           "--metrics_address=127.0.0.1:0", "--web_address=127.0.0.1:0",
                           "--foxglove_address=127.0.0.1:0", "--lidar=sim://messy_indoor?speed=9"},
                          dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("speed"));
  std::filesystem::remove_all(dir);
}

TEST(CaptureSourceIntegrationTest, LoopedR2000CaptureStreamsScans) {
  const std::string dir = testing::MakeTempDir();
  const std::string capture = legd::testing::DataDir() + "/r2000/dump_r2000_C_large.txt";
  // --config=/dev/null: built-in defaults, the built-in model.
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=/dev/null", "--lidar=capture://" + capture + "?loop=true&rate=2"});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  double scans = 0;
  for (int i = 0; i < 200 && scans < 20; ++i) {
    absl::SleepFor(absl::Milliseconds(50));
    auto body =
        testing::HttpGet("http://" + (*daemon)->metrics_address() + "/metrics", absl::Seconds(5));
    ASSERT_TRUE(body.ok()) << body.status();
    const auto m = ParseMetrics(*body);
    if (m.count("legd_scans_total")) scans = m.at("legd_scans_total");
  }
  EXPECT_GE(scans, 20) << "a looped capture keeps producing scans";
  client::LegdClient client((*daemon)->grpc_address(), absl::Seconds(5));
  auto st = client.GetStatus();
  ASSERT_TRUE(st.ok());
  for (const auto& c : st->components()) {
    if (c.name() == "source") {
      EXPECT_EQ(c.state(), v1::COMPONENT_STATE_RUNNING) << c.detail();
    }
  }
  (*daemon)->process().Signal(SIGTERM);
  const auto code = (*daemon)->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value()) << "stop with a streaming source within 3 s";
  EXPECT_EQ(*code, 0);
  std::filesystem::remove_all(dir);
}

// Starts r2000-emulator and reads back its HTTP port.
std::unique_ptr<testing::Subprocess> StartEmulator(const std::string& dir, int port, int* bound,
                                                   const std::string& scenario = "") {
  const std::string ready = dir + "/emulator.json";
  std::filesystem::remove(ready);
  std::vector<std::string> args{testing::BinaryPath("r2000-emulator"),
                                "--http_port=" + std::to_string(port), "--ready_file=" + ready};
  if (!scenario.empty()) args.push_back("--scenario=" + scenario);
  auto p = std::make_unique<testing::Subprocess>(args, dir);
  for (int i = 0; i < 200 && !std::filesystem::exists(ready); ++i)
    absl::SleepFor(absl::Milliseconds(20));
  *bound = nlohmann::json::parse(testing::ReadFile(ready))["http_port"].get<int>();
  return p;
}

double WaitForMetric(const std::string& metrics_address, const std::string& name, double at_least) {
  double v = -1;
  for (int i = 0; i < 300 && v < at_least; ++i) {
    absl::SleepFor(absl::Milliseconds(50));
    auto body = testing::HttpGet("http://" + metrics_address + "/metrics", absl::Seconds(5));
    if (!body.ok()) continue;
    const auto m = ParseMetrics(*body);
    if (m.count(name)) v = m.at(name);
  }
  return v;
}

v1::ComponentStatus SourceComponent(const std::string& grpc_address) {
  client::LegdClient client(grpc_address, absl::Seconds(5));
  auto st = client.GetStatus();
  EXPECT_TRUE(st.ok()) << st.status();
  for (const auto& c : st->components()) {
    if (c.name() == "source") return c;
  }
  return {};
}

// The device vanishes: legd stays up, degraded, and says why; it comes
// back on the same port (`restart`) and legd reconnects by itself; then
// legd stops on SIGTERM within 3 s with a live source.
void RideOutARestartAndStop(
    testing::DaemonProcess* daemon, std::unique_ptr<testing::Subprocess>* emulator, int port,
    const std::function<std::unique_ptr<testing::Subprocess>(int* bound)>& restart) {
  (*emulator)->Signal(SIGKILL);
  (*emulator)->Wait(absl::Seconds(5));
  v1::ComponentStatus source = SourceComponent(daemon->grpc_address());
  for (int i = 0; i < 100 && source.state() != v1::COMPONENT_STATE_DEGRADED; ++i) {
    absl::SleepFor(absl::Milliseconds(50));
    source = SourceComponent(daemon->grpc_address());
  }
  EXPECT_EQ(source.state(), v1::COMPONENT_STATE_DEGRADED) << source.detail();
  EXPECT_THAT(source.detail(), HasSubstr("reconnecting"));

  int again = 0;
  *emulator = restart(&again);
  ASSERT_EQ(again, port);
  EXPECT_GE(WaitForMetric(daemon->metrics_address(), "legd_lidar_reconnects_total", 1), 1);
  EXPECT_EQ(WaitForMetric(daemon->metrics_address(), "legd_lidar_connected", 1), 1);

  daemon->process().Signal(SIGTERM);
  const auto code = daemon->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value()) << "stop with a live source within 3 s";
  EXPECT_EQ(*code, 0);
}

TEST(R2000SourceIntegrationTest, LegdStreamsFromTheEmulatorAndRidesOutItsRestart) {
  const std::string dir = testing::MakeTempDir();
  int port = 0;
  auto emulator = StartEmulator(dir, 0, &port);
  const std::string cfg = dir + "/legd.textproto";
  std::ofstream(cfg) << "perception { classifier { model_path: \"" << testing::SourceDir()
                     << "/models/default.legmodel\" } }\n";
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=" + cfg,
            "--lidar=r2000://127.0.0.1:" + std::to_string(port) + "?scan_frequency_hz=20"});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  const std::string metrics = (*daemon)->metrics_address();
  EXPECT_GE(WaitForMetric(metrics, "legd_scans_total", 20), 20);
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected", 1), 1);
  auto source = SourceComponent((*daemon)->grpc_address());
  EXPECT_EQ(source.state(), v1::COMPONENT_STATE_RUNNING) << source.detail();
  EXPECT_THAT(source.detail(), HasSubstr("Pepperl+Fuchs"));

  ASSERT_NO_FATAL_FAILURE(RideOutARestartAndStop(
      daemon->get(), &emulator, port, [&](int* bound) { return StartEmulator(dir, port, bound); }));
  // legd released its handle on the way out.
  emulator->Signal(SIGTERM);
  ASSERT_TRUE(emulator->Wait(absl::Seconds(5)).has_value());
  EXPECT_THAT(emulator->Stdout(), HasSubstr(" 0 handles open"));
  std::filesystem::remove_all(dir);
}

// The SICK and Hokuyo daemon sources, each against its emulator serving the
// crossing scenario: legd detects the walkers, rides out the device's
// restart, and stops promptly.
struct LiveLaser {
  const char* name;  // the test's
  const char* emulator;
  std::vector<std::string> emulator_args;
  std::string uri_scheme;   // "sick://127.0.0.1:PORT..."
  std::string uri_params;   // after the port
  const char* device_text;  // in the source's RUNNING detail
};

class LiveLaserSourceTest : public ::testing::TestWithParam<LiveLaser> {};

std::unique_ptr<testing::Subprocess> StartLaserEmulator(const std::string& dir,
                                                        const LiveLaser& laser, int port,
                                                        int* bound) {
  const std::string ready = dir + "/laser.json";
  std::filesystem::remove(ready);
  std::vector<std::string> args{testing::BinaryPath(laser.emulator),
                                "--port=" + std::to_string(port), "--ready_file=" + ready,
                                "--scenario=crossing"};
  args.insert(args.end(), laser.emulator_args.begin(), laser.emulator_args.end());
  auto p = std::make_unique<testing::Subprocess>(args, dir);
  for (int i = 0; i < 250 && !std::filesystem::exists(ready); ++i)
    absl::SleepFor(absl::Milliseconds(20));
  *bound = std::filesystem::exists(ready)
               ? nlohmann::json::parse(testing::ReadFile(ready))["port"].get<int>()
               : 0;
  return p;
}

TEST_P(LiveLaserSourceTest, LegdDetectsFromTheEmulatorAndRidesOutItsRestart) {
  const LiveLaser& laser = GetParam();
  const std::string dir = testing::MakeTempDir();
  int port = 0;
  auto emulator = StartLaserEmulator(dir, laser, 0, &port);
  ASSERT_GT(port, 0) << emulator->Stderr();
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=/dev/null", "--lidar=" + laser.uri_scheme +
                                      "://127.0.0.1:" + std::to_string(port) + laser.uri_params});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  const std::string metrics = (*daemon)->metrics_address();
  EXPECT_GE(WaitForMetric(metrics, "legd_scans_total", 20), 20) << (*daemon)->process().Stderr();
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected", 1), 1);
  // The scans' geometry is right: the crossing's walkers are tracked.
  EXPECT_GE(WaitForMetric(metrics, "legd_tracked_people", 1), 1);
  auto source = SourceComponent((*daemon)->grpc_address());
  EXPECT_EQ(source.state(), v1::COMPONENT_STATE_RUNNING) << source.detail();
  EXPECT_THAT(source.detail(), HasSubstr(laser.device_text));
  EXPECT_THAT(source.detail(),
              HasSubstr(laser.uri_scheme + "://127.0.0.1:" + std::to_string(port)));

  ASSERT_NO_FATAL_FAILURE(RideOutARestartAndStop(daemon->get(), &emulator, port, [&](int* bound) {
    return StartLaserEmulator(dir, laser, port, bound);
  }));
  emulator->Signal(SIGTERM);
  emulator->Wait(absl::Seconds(5));
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Lasers, LiveLaserSourceTest,
    ::testing::Values(
        LiveLaser{
            "TiM571ColaB", "sick-emulator", {"--model=tim571", "--dialect=b"}, "sick", "", "TiM"},
        LiveLaser{"Lms511ColaA",
                  "sick-emulator",
                  {"--model=lms511", "--dialect=a", "--require_login"},
                  "sick",
                  "?dialect=a",
                  "LMS"},
        LiveLaser{"Ust10lx", "hokuyo-emulator", {"--model=UST-10LX"}, "hokuyo", "", "UST-10LX"}),
    [](const ::testing::TestParamInfo<LiveLaser>& laser_info) {
      return std::string(laser_info.param.name);
    });

TEST(SimSourceIntegrationTest, TheDefaultSourceIsTheSimulationThroughTheDriver) {
  const std::string dir = testing::MakeTempDir();
  auto daemon = testing::DaemonProcess::Start(dir, {"--config=/dev/null"});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  const std::string metrics = (*daemon)->metrics_address();
  EXPECT_GE(WaitForMetric(metrics, "legd_mot_ground_truth_total", 50), 50);
  EXPECT_GE(WaitForMetric(metrics, "legd_mot_matches_total", 10), 10);
  EXPECT_EQ(WaitForMetric(metrics, "legd_lidar_connected", 1), 1);
  const auto source = SourceComponent((*daemon)->grpc_address());
  EXPECT_EQ(source.state(), v1::COMPONENT_STATE_RUNNING) << source.detail();
  EXPECT_THAT(source.detail(), HasSubstr("sim://messy_indoor"));
  EXPECT_THAT(source.detail(), HasSubstr("R2000 emulator on 127.0.0.1:"));
  (*daemon)->process().Signal(SIGTERM);
  const auto code = (*daemon)->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value()) << "stop with the simulation running within 3 s";
  EXPECT_EQ(*code, 0);
  std::filesystem::remove_all(dir);
}

TEST(FollowingIntegrationTest, TheDemoConfigFollowsTheTargetInTheSimulation) {
  const std::string dir = testing::MakeTempDir();
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=" + testing::SourceDir() + "/deploy/demo.textproto",
            "--lidar=sim://crossing?seed=2"});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  const std::string metrics = (*daemon)->metrics_address();
  EXPECT_EQ(WaitForMetric(metrics, "legd_lock_state{state=\"locked\"}", 1), 1) << "LOCKED";
  EXPECT_GE(WaitForMetric(metrics, "legd_setpoint_linear_meters_per_second", 0.2), 0.2)
      << "the robot drives";
  EXPECT_GE(WaitForMetric(metrics, "legd_lock_events_total{kind=\"locked\"}", 1), 1);
  const auto motors = [&] {
    client::LegdClient client((*daemon)->grpc_address(), absl::Seconds(5));
    auto st = client.GetStatus();
    for (const auto& c : st->components()) {
      if (c.name() == "motors") return c;
    }
    return v1::ComponentStatus();
  }();
  EXPECT_EQ(motors.state(), v1::COMPONENT_STATE_RUNNING);
  EXPECT_THAT(motors.detail(), HasSubstr("sim"));
  (*daemon)->process().Signal(SIGTERM);
  const auto code = (*daemon)->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  // A LiDAR that is not simulated cannot drive the simulated robot.
  auto r = testing::RunCommand({testing::BinaryPath("legd"), "--grpc_address=127.0.0.1:0",
                                "--metrics_address=127.0.0.1:0", "--web_address=127.0.0.1:0",
                                "--foxglove_address=127.0.0.1:0", "--lidar=none", "--motors=sim"},
                               dir, absl::Seconds(20));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("motors: sim moves the simulated robot"));
  std::filesystem::remove_all(dir);
}

TEST(FollowingIntegrationTest, LegdDrivesARoboClawAndLeavesItStopped) {
  auto emu = roboclaw::RoboClawEmulator::Start();
  ASSERT_TRUE(emu.ok()) << emu.status();
  const std::string dir = testing::MakeTempDir();
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=" + testing::SourceDir() + "/deploy/demo.textproto",
            "--lidar=sim://crossing?seed=2",
            "--motors=roboclaw://" + (*emu)->device() + "?serial_timeout_ms=300"});
  ASSERT_TRUE(daemon.ok()) << daemon.status();
  // Following the target: the wheels are commanded forward.
  bool driven = false;
  for (int i = 0; i < 200 && !driven; ++i) {
    absl::SleepFor(absl::Milliseconds(50));
    const auto w = (*emu)->wheels();
    driven = w.target_qpps[0] > 1000 && w.target_qpps[1] > 1000;
  }
  EXPECT_TRUE(driven);
  EXPECT_EQ((*emu)->wheels().serial_timeout_ms, 300);
  (*daemon)->process().Signal(SIGTERM);
  const auto code = (*daemon)->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  // The last command legd sent was a stop (not left to the device's timeout).
  const auto w = (*emu)->wheels();
  EXPECT_EQ(w.last_commanded_qpps[0], 0);
  EXPECT_EQ(w.last_commanded_qpps[1], 0);
  std::filesystem::remove_all(dir);
}

// The LiDAR's pose in the odometry frame that a frame's clusters imply: the
// rigid transform taking their sensor-frame positions (the same scan's
// FRAME_SENSOR frame, clusters matched by id) onto their odom positions,
// from the two clusters farthest apart.
std::optional<Rigid2> ImpliedSensorPose(const v1::LegClusterFrame& sensor,
                                        const v1::LegClusterFrame& odom) {
  std::map<uint32_t, std::pair<double, double>> in_sensor;
  for (const auto& c : sensor.clusters()) in_sensor[c.id()] = {c.x_m(), c.y_m()};
  double best = 0;
  std::optional<Rigid2> pose;
  for (const auto& a : odom.clusters()) {
    for (const auto& b : odom.clusters()) {
      if (!in_sensor.count(a.id()) || !in_sensor.count(b.id())) continue;
      const auto [sax, say] = in_sensor[a.id()];
      const auto [sbx, sby] = in_sensor[b.id()];
      const double d = std::hypot(sbx - sax, sby - say);
      if (d <= best) continue;
      best = d;
      const double yaw =
          std::atan2(b.y_m() - a.y_m(), b.x_m() - a.x_m()) - std::atan2(sby - say, sbx - sax);
      Rigid2 r{0, 0, yaw};
      double rx, ry;
      r.Rotate(sax, say, &rx, &ry);
      r.x = a.x_m() - rx;
      r.y = a.y_m() - ry;
      pose = r;
    }
  }
  return pose;
}

// A live LiDAR brings no odometry: its scans are posed by the RoboClaw's
// encoders and the mounting pose. legd follows a person pacing in front of
// a LiDAR that never moves (the emulators are not coupled), so the wheels
// turn while the scene stands still; the pose the clusters' FRAME_ODOM
// positions imply must start at the mount and travel with the wheels.
TEST(FollowingIntegrationTest, ALiveLidarsScansArePosedByTheWheelsAndTheMount) {
  const std::string dir = testing::MakeTempDir();
  const std::string scenario = dir + "/pacing.textproto";
  std::ofstream(scenario) << R"pb(
    name: "pacing"
    target_id: 1
    lidar { samples_per_scan: 900 scan_frequency_hz: 20 range_noise_m: 0.01 max_range_m: 30 }
    walls {
      from { x_m: -4 y_m: -4 }
      to { x_m: 8 y_m: -4 }
    }
    walls {
      from { x_m: 8 y_m: -4 }
      to { x_m: 8 y_m: 4 }
    }
    walls {
      from { x_m: 8 y_m: 4 }
      to { x_m: -4 y_m: 4 }
    }
    walls {
      from { x_m: -4 y_m: 4 }
      to { x_m: -4 y_m: -4 }
    }
    circles {
      center { x_m: 4 y_m: 2.5 }
      radius_m: 0.15
    }
    people {
      id: 1
      speed_mps: 0.6
      path {
        waypoints { x_m: 2.5 y_m: -1.2 }
        waypoints { x_m: 2.5 y_m: 1.2 }
        loop: true
      }
    }
  )pb";
  int port = 0;
  auto emulator = StartEmulator(dir, 0, &port, scenario);
  auto motors = roboclaw::RoboClawEmulator::Start();
  ASSERT_TRUE(motors.ok()) << motors.status();
  const std::string cfg = dir + "/legd.textproto";
  // Following off until both streams run, so their first scans are at rest.
  std::ofstream(cfg)
      << "following { enabled_on_start: false lock { lock_on_start: LOCK_ON_START_NEAREST } }\n"
         "robot { sensor_x_m: 0.2 }\n";
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=" + cfg,
            absl::StrCat("--lidar=r2000://127.0.0.1:", port,
                         "?scan_frequency_hz=20&samples_per_scan=900"),
            "--motors=roboclaw://" + (*motors)->device() + "?serial_timeout_ms=300"});
  ASSERT_TRUE(daemon.ok()) << daemon.status();

  // Both frames of every scan for 4 s.
  std::map<uint64_t, v1::LegClusterFrame> in_sensor, in_odom;
  legd::Mutex mu;
  const auto watch = [&](v1::CoordinateFrame frame, std::map<uint64_t, v1::LegClusterFrame>* into) {
    client::LegdClient c((*daemon)->grpc_address(), absl::Seconds(5));
    v1::StreamLegClustersRequest r;
    r.set_frame(frame);
    (void)c.WatchLegClusters(
        r,
        [&](const v1::LegClusterFrame& f) {
          legd::MutexLock l(&mu);
          (*into)[f.scan_sequence()] = f;
          return true;
        },
        absl::Seconds(4));
  };
  std::thread sensor_reader(watch, v1::FRAME_SENSOR, &in_sensor);
  std::thread odom_reader(watch, v1::FRAME_ODOM, &in_odom);
  const auto both_streaming = [&] {
    legd::MutexLock l(&mu);
    for (const auto& [seq, f] : in_odom) {
      if (in_sensor.count(seq)) return true;
    }
    return false;
  };
  for (int i = 0; i < 200 && !both_streaming(); ++i) absl::SleepFor(absl::Milliseconds(10));
  ASSERT_TRUE(both_streaming());
  client::LegdClient control((*daemon)->grpc_address(), absl::Seconds(5));
  ASSERT_TRUE(control.SetFollowing(true).ok());
  sensor_reader.join();
  odom_reader.join();
  const auto w = (*motors)->wheels();
  (*daemon)->process().Signal(SIGTERM);
  ASSERT_TRUE((*daemon)->process().Wait(absl::Seconds(3)).has_value());

  std::vector<std::pair<uint64_t, Rigid2>> poses;
  for (const auto& [seq, f] : in_odom) {
    EXPECT_EQ(f.frame_id(), "odom") << "scan " << seq << " has a pose from the wheels";
    if (!in_sensor.count(seq)) continue;
    if (auto p = ImpliedSensorPose(in_sensor.at(seq), f)) poses.emplace_back(seq, *p);
  }
  ASSERT_GE(poses.size(), 20u);
  // The first scans: the robot still at the odometry origin, the LiDAR
  // 0.2 m ahead of it.
  const Rigid2& first = poses.front().second;
  EXPECT_NEAR(first.x, 0.2, 0.03) << "scan " << poses.front().first;
  EXPECT_NEAR(first.y, 0.0, 0.03);
  EXPECT_NEAR(std::remainder(first.yaw, 2 * M_PI), 0.0, 0.03);
  // Then it travelled with the wheels: at most as far as they rolled (the
  // driver's default counts per turn, gearing and wheel radius), and a good
  // part of it.
  const Rigid2& last = poses.back().second;
  const double moved_m = std::hypot(last.x - first.x, last.y - first.y);
  const roboclaw::RoboClawOptions o;
  const auto metres = [&](int64_t counts) {
    return roboclaw::CountsToMetres(counts, o.wheel_radius_m, o.counts_per_rev, o.gear_ratio);
  };
  const double rolled_m = 0.5 * (metres(w.encoder[0]) + metres(w.encoder[1]));
  std::cout << poses.size() << " scans posed; first (" << first.x << ", " << first.y << ", "
            << first.yaw << "), last (" << last.x << ", " << last.y << ", " << last.yaw
            << "); moved " << moved_m << " m, wheels rolled " << rolled_m << " m\n";
  EXPECT_GT(rolled_m, 0.5) << "legd drove the wheels";
  EXPECT_GT(moved_m, 0.4 * rolled_m) << "rolled " << rolled_m << " m";
  EXPECT_LT(moved_m, rolled_m + 0.05) << "rolled " << rolled_m << " m";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd
