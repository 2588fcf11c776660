// Starts the real legd binary and drives it from outside, as a supervisor,
// legctl, Prometheus and a second instance would.

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "absl/strings/match.h"
#include "absl/time/clock.h"
#include "client/legd_client.h"
#include "gmock/gmock.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "grpcpp/create_channel.h"
#include "gtest/gtest.h"
#include "tests/testing/daemon_process.h"
#include "tests/testing/notify_socket.h"

namespace legd {
namespace {

using testing::BinaryPath;
using testing::DaemonProcess;
using ::testing::HasSubstr;
using testing::RunCommand;

class DaemonIntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir();
    ASSERT_FALSE(dir_.empty());
    started_before_ = absl::Now();
    auto d = DaemonProcess::Start(dir_);
    ASSERT_TRUE(d.ok()) << d.status();
    daemon_ = std::move(*d);
  }
  void TearDown() override {
    daemon_.reset();
    std::filesystem::remove_all(dir_);
  }

  std::string dir_;
  absl::Time started_before_;
  std::unique_ptr<DaemonProcess> daemon_;
};

TEST_F(DaemonIntegrationTest, LegctlHealthReportsServing) {
  const auto r =
      RunCommand({BinaryPath("legctl"), "--address=" + daemon_->grpc_address(), "health"}, dir_);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("SERVING"));
  const auto per_service = RunCommand({BinaryPath("legctl"), "--address=" + daemon_->grpc_address(),
                                       "--service=legd.v1.Daemon", "health"},
                                      dir_);
  EXPECT_EQ(per_service.exit_code, 0) << per_service.err;
  const auto unknown = RunCommand({BinaryPath("legctl"), "--address=" + daemon_->grpc_address(),
                                   "--service=no.such.Service", "health"},
                                  dir_);
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_THAT(unknown.err, HasSubstr("unknown"));
}

TEST_F(DaemonIntegrationTest, GetStatusDescribesTheDaemon) {
  client::LegdClient client(daemon_->grpc_address(), absl::Seconds(5));
  auto st = client.GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_FALSE(st->version().empty());
  EXPECT_EQ(st->grpc_version(), "1.51.1");
  // Counted from the daemon's start: after this test started it, and on.
  EXPECT_GT(st->uptime_s(), 0.0);
  EXPECT_LE(st->uptime_s(), absl::ToDoubleSeconds(absl::Now() - started_before_));
  auto again = client.GetStatus();
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_GE(again->uptime_s(), st->uptime_s());
  EXPECT_EQ(st->config().grpc_listen_address(), daemon_->grpc_address());
  EXPECT_EQ(st->config().metrics_listen_address(), daemon_->metrics_address());
  EXPECT_EQ(st->config().effective().heartbeat().period_s(), 1.0);
  std::map<std::string, v1::ComponentState> states;
  for (const auto& c : st->components()) states[c.name()] = c.state();
  EXPECT_EQ(states["grpc_server"], v1::COMPONENT_STATE_RUNNING);
  EXPECT_EQ(states["metrics"], v1::COMPONENT_STATE_RUNNING);

  const auto text =
      RunCommand({BinaryPath("legctl"), "--address=" + daemon_->grpc_address(), "status"}, dir_);
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("grpc_server"));
  const auto json = RunCommand(
      {BinaryPath("legctl"), "--address=" + daemon_->grpc_address(), "status", "--json"}, dir_);
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(json.out, HasSubstr("\"uptime_s\""));
  EXPECT_EQ(std::count(json.out.begin(), json.out.end(), '\n'), 1) << "one line";
  // $LEGD_ADDRESS stands for --address; a flag given still wins.
  const auto env = RunCommand({BinaryPath("legctl"), "health", "--json"}, dir_, absl::Seconds(30),
                              {"LEGD_ADDRESS=" + daemon_->grpc_address()});
  EXPECT_EQ(env.exit_code, 0) << env.err;
  EXPECT_EQ(env.out, "{\"status\":\"SERVING\"}\n");
  const auto flag_wins =
      RunCommand({BinaryPath("legctl"), "--address=127.0.0.1:1", "--timeout_seconds=1", "health"},
                 dir_, absl::Seconds(30), {"LEGD_ADDRESS=" + daemon_->grpc_address()});
  EXPECT_EQ(flag_wins.exit_code, 3) << flag_wins.out;
}

// legctl --json passes the server's error details on: scripts branch on
// the reason and the field, not on the words of the message.
TEST_F(DaemonIntegrationTest, LegctlJsonErrorsCarryTheReasonAndTheField) {
  const auto missing = RunCommand(
      {BinaryPath("legctl"), "--address=" + daemon_->grpc_address(), "--json", "lock", "99999999"},
      dir_);
  EXPECT_EQ(missing.exit_code, 1) << missing.err;
  EXPECT_THAT(missing.out, HasSubstr("\"code\":\"NOT_FOUND\""));
  EXPECT_THAT(missing.out, HasSubstr("\"reason\":\"TRACK_NOT_FOUND\""));
  const auto bad = RunCommand({BinaryPath("legctl"), "--address=" + daemon_->grpc_address(),
                               "--json", "record", "start", "relative.mcap"},
                              dir_);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.out, HasSubstr("\"reason\":\"INVALID_FIELD\""));
  EXPECT_THAT(bad.out, HasSubstr("\"field_violations\":[{\"field\":\"path\""));
}

// Daemon.UpdateConfig through legctl: a limit changes while legd runs and
// GetStatus shows it; a dry run and a refused update change nothing.
TEST_F(DaemonIntegrationTest, LegctlConfigSetChangesALimitWhileLegdRuns) {
  const std::string address = "--address=" + daemon_->grpc_address();
  const auto dry = RunCommand({BinaryPath("legctl"), address, "config", "set", "--dry_run",
                               "following.controller.max_linear_mps=0.6"},
                              dir_);
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_THAT(dry.out, HasSubstr("would set"));
  auto st = client::LegdClient(daemon_->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(st->config().updates_total(), 0u);
  EXPECT_EQ(st->config().effective().following().controller().max_linear_mps(), 1.5);

  const auto set =
      RunCommand({BinaryPath("legctl"), address, "config", "set",
                  "following.controller.max_linear_mps=0.6", "following.lock.occluded_timeout_s=4"},
                 dir_);
  EXPECT_EQ(set.exit_code, 0) << set.err;
  EXPECT_THAT(set.out, HasSubstr("max_linear_mps: 0.6"));
  EXPECT_THAT(set.out, HasSubstr("config update 1 applied"));
  st = client::LegdClient(daemon_->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_EQ(st->config().updates_total(), 1u);
  EXPECT_EQ(st->config().effective().following().controller().max_linear_mps(), 0.6);
  EXPECT_EQ(st->config().effective().following().lock().occluded_timeout_s(), 4);
  EXPECT_THAT(std::vector<std::string>(st->config().last_update_paths().begin(),
                                       st->config().last_update_paths().end()),
              ::testing::ElementsAre("following.controller.max_linear_mps",
                                     "following.lock.occluded_timeout_s"));
  const auto get =
      RunCommand({BinaryPath("legctl"), address, "config", "get", "following.controller"}, dir_);
  EXPECT_EQ(get.exit_code, 0) << get.err;
  EXPECT_THAT(get.out, HasSubstr("max_linear_mps: 0.6"));

  const auto refused = RunCommand(
      {BinaryPath("legctl"), address, "--json", "config", "set", "server.grpc_address=0.0.0.0:1"},
      dir_);
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  EXPECT_THAT(refused.out, HasSubstr("\"reason\":\"INVALID_FIELD\""));
  EXPECT_THAT(refused.out, HasSubstr("\"field\":\"update_mask\""));
  const auto bad_value = RunCommand({BinaryPath("legctl"), address, "--json", "config", "set",
                                     "following.controller.max_linear_mps=99"},
                                    dir_);
  EXPECT_EQ(bad_value.exit_code, 1) << bad_value.err;
  EXPECT_THAT(bad_value.out, HasSubstr("\"field\":\"config.following.controller.max_linear_mps\""));
  st = client::LegdClient(daemon_->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->config().updates_total(), 1u) << "a refused update changes nothing";
  EXPECT_EQ(st->config().effective().following().controller().max_linear_mps(), 0.6);
}

TEST_F(DaemonIntegrationTest, ReflectionListsTheServices) {
  namespace refl = grpc::reflection::v1alpha;
  auto channel = grpc::CreateChannel(daemon_->grpc_address(), grpc::InsecureChannelCredentials());
  auto stub = refl::ServerReflection::NewStub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  auto stream = stub->ServerReflectionInfo(&ctx);
  refl::ServerReflectionRequest req;
  req.set_list_services("*");
  ASSERT_TRUE(stream->Write(req));
  stream->WritesDone();
  refl::ServerReflectionResponse resp;
  ASSERT_TRUE(stream->Read(&resp));
  std::vector<std::string> names;
  for (const auto& s : resp.list_services_response().service()) names.push_back(s.name());
  EXPECT_THAT(names, ::testing::Contains("legd.v1.Daemon"));
  EXPECT_THAT(names, ::testing::Contains("grpc.health.v1.Health"));
  while (stream->Read(&resp)) {
  }
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(DaemonIntegrationTest, MetricsEndpointPassesPromtool) {
  auto body =
      testing::HttpGet("http://" + daemon_->metrics_address() + "/metrics", absl::Seconds(5));
  ASSERT_TRUE(body.ok()) << body.status();
  EXPECT_THAT(*body, HasSubstr("legd_build_info{"));
  EXPECT_THAT(*body, HasSubstr("process_start_time_seconds "));
  // One series per state: the current one 1, the others 0.
  EXPECT_THAT(*body,
              HasSubstr("legd_component_state{component=\"grpc_server\",state=\"running\"} 1"));
  EXPECT_THAT(*body,
              HasSubstr("legd_component_state{component=\"grpc_server\",state=\"failed\"} 0"));
  EXPECT_THAT(*body, HasSubstr("legd_lock_state{state=\"unlocked\"} 1"));
  EXPECT_THAT(*body, HasSubstr("legd_lock_state{state=\"lost\"} 0"));
  EXPECT_THAT(*body, HasSubstr("legd_emergency_stop 0"));
  EXPECT_THAT(*body, HasSubstr("legd_following_enabled "));
  const std::string path = dir_ + "/metrics.txt";
  {
    std::ofstream out(path);
    out << *body;
  }
  // promtool reads the exposition on stdin; run it through sh for the redirect.
  const auto r = RunCommand({"/bin/sh", "-c", "promtool check metrics < " + path}, dir_);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST_F(DaemonIntegrationTest, HeartbeatOncePerSecond) {
  absl::SleepFor(absl::Milliseconds(2600));
  const std::string out = daemon_->process().Stdout();
  int lines = 0;
  for (size_t pos = 0; (pos = out.find("legd up ", pos)) != std::string::npos; ++pos) ++lines;
  // ~2.6 s of a 1 s heartbeat: 2 lines, tolerant of a slow start.
  EXPECT_GE(lines, 1);
  EXPECT_LE(lines, 3);
}

TEST_F(DaemonIntegrationTest, SigtermExitsCleanlyWithinThreeSeconds) {
  const absl::Time start = absl::Now();
  daemon_->process().Signal(SIGTERM);
  const auto code = daemon_->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value()) << "legd still running 3 s after SIGTERM";
  EXPECT_EQ(*code, 0) << daemon_->process().Stderr();
  EXPECT_LT(absl::Now() - start, absl::Seconds(3));
  EXPECT_THAT(daemon_->process().Stderr(), HasSubstr("received SIGTERM"));
  // Once stopped, the client reports it unreachable with a one-line error.
  const auto r = RunCommand({BinaryPath("legctl"), "--address=" + daemon_->grpc_address(),
                             "--timeout_seconds=1", "health"},
                            dir_);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("unreachable"));
}

TEST_F(DaemonIntegrationTest, SigintAlsoStops) {
  daemon_->process().Signal(SIGINT);
  const auto code = daemon_->process().Wait(absl::Seconds(3));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST_F(DaemonIntegrationTest, SecondInstanceOnSamePortFails) {
  const auto r = RunCommand({BinaryPath("legd"), "--grpc_address=" + daemon_->grpc_address(),
                             "--metrics_address=127.0.0.1:0", "--web_address=127.0.0.1:0",
                             "--foxglove_address=127.0.0.1:0"},
                            dir_, absl::Seconds(10));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("address already in use"));
  // And the first is unharmed.
  client::LegdClient client(daemon_->grpc_address(), absl::Seconds(5));
  auto health = client.CheckHealth();
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(DaemonIntegrationTest, SecondInstanceOnSameMetricsPortFails) {
  const auto r = RunCommand({BinaryPath("legd"), "--grpc_address=127.0.0.1:0",
                             "--metrics_address=" + daemon_->metrics_address(),
                             "--web_address=127.0.0.1:0", "--foxglove_address=127.0.0.1:0"},
                            dir_, absl::Seconds(10));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot serve metrics"));
}

TEST_F(DaemonIntegrationTest, SecondInstanceOnSameWebPortFails) {
  auto st = client::LegdClient(daemon_->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  std::string web;
  for (const auto& c : st->components()) {
    if (c.name() == "web") web = c.detail();  // http://127.0.0.1:PORT/
  }
  ASSERT_FALSE(web.empty());
  const std::string address = web.substr(7, web.size() - 8);
  const auto r =
      RunCommand({BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
                  "--web_address=" + address, "--foxglove_address=127.0.0.1:0"},
                 dir_, absl::Seconds(10));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("live view"));
}

// The Foxglove port is a viewer's (and foxglove_bridge's default): taken,
// it does not keep a robot from starting, and the status says why.
TEST_F(DaemonIntegrationTest, SecondInstanceOnSameFoxglovePortRunsWithoutIt) {
  auto st = client::LegdClient(daemon_->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  std::string foxglove;
  for (const auto& c : st->components()) {
    if (c.name() == "foxglove")
      foxglove = c.detail();  // ws://127.0.0.1:PORT (foxglove.websocket.v1)
  }
  ASSERT_THAT(foxglove, HasSubstr("ws://127.0.0.1:"));
  const std::string address = foxglove.substr(5, foxglove.find(' ') - 5);
  auto second = testing::DaemonProcess::Start(dir_, {"--foxglove_address=" + address});
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ((*second)->foxglove_address(), "");
  auto st2 = client::LegdClient((*second)->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st2.ok()) << st2.status();
  bool failed = false;
  for (const auto& c : st2->components()) {
    if (c.name() != "foxglove") continue;
    EXPECT_EQ(c.state(), v1::COMPONENT_STATE_FAILED);
    EXPECT_THAT(c.detail(), HasSubstr("cannot serve the Foxglove connection on " + address));
    failed = true;
  }
  EXPECT_TRUE(failed);
}

// Under systemd (Type=notify, WatchdogSec=), with a stand-in for its
// notification socket: ready once serving, keep-alives from the running
// motion loop, STOPPING=1 on SIGTERM.
TEST(DaemonStartupTest, UnderSystemdItSaysReadyFeedsTheWatchdogAndSaysStopping) {
  const std::string dir = testing::MakeTempDir();
  testing::NotifySocket notify;
  ASSERT_TRUE(notify.bound());
  auto d = DaemonProcess::Start(dir, {}, absl::Seconds(20),
                                {"NOTIFY_SOCKET=" + notify.path(), "WATCHDOG_USEC=400000"});
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_THAT(notify.Receive(),
              HasSubstr("READY=1\nSTATUS=serving gRPC on " + (*d)->grpc_address()));
  int keep_alives = 0;
  for (int i = 0; i < 50 && keep_alives < 3; ++i) {
    if (notify.Receive() == "WATCHDOG=1") ++keep_alives;
  }
  EXPECT_EQ(keep_alives, 3) << "the watchdog is not fed (every 0.1 s here)";
  (*d)->process().Signal(SIGTERM);
  bool stopping = false;
  for (int i = 0; i < 100 && !stopping; ++i)
    stopping = absl::StartsWith(notify.Receive(), "STOPPING=1");
  EXPECT_TRUE(stopping);
  EXPECT_EQ((*d)->process().Wait(absl::Seconds(20)), 0);
  std::filesystem::remove_all(dir);
}

TEST(DaemonStartupTest, AWatchdogTimeoutItCannotReadStopsItWithCodeTwo) {
  const std::string dir = testing::MakeTempDir();
  const auto r =
      RunCommand({BinaryPath("legd"), "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
                  "--web_address=none", "--foxglove_address=none", "--lidar=none"},
                 dir, absl::Seconds(20), {"WATCHDOG_USEC=soon"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("WATCHDOG_USEC=soon"));
  std::filesystem::remove_all(dir);
}

TEST(DaemonStartupTest, BadConfigExitsWithCodeTwoNamingTheField) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/bad.textproto";
  {
    std::ofstream out(path);
    out << "server { grpc_adress: \"127.0.0.1:1\" }\n";
  }
  auto r = RunCommand({BinaryPath("legd"), "--config=" + path}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("grpc_adress"));
  {
    std::ofstream out(path);
    out << "heartbeat { period_s: -1 }\n";
  }
  r = RunCommand({BinaryPath("legd"), "--config=" + path}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("heartbeat.period_s"));
  r = RunCommand({BinaryPath("legd"), "--config=" + dir + "/missing.textproto"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing.textproto"));
  r = RunCommand({BinaryPath("legd"), "--log_level=loud"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("loud"));
  r = RunCommand({BinaryPath("legd"), "--grpc_address=nohost"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("server.grpc_address"));
  std::filesystem::remove_all(dir);
}

TEST(DaemonStartupTest, PrintConfigShowsEveryDefaultAndFlagOverrides) {
  const std::string dir = testing::MakeTempDir();
  const auto r =
      RunCommand({BinaryPath("legd"), "--print_config", "--grpc_address=0.0.0.0:6000"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("grpc_address: \"0.0.0.0:6000\""));
  EXPECT_THAT(r.out, HasSubstr("metrics_address: \"127.0.0.1:9464\""));
  EXPECT_THAT(r.out, HasSubstr("period_s: 1"));
  EXPECT_THAT(r.out, HasSubstr("level: LOG_LEVEL_INFO"));
  // The default source, typed: every option of the kind with its default.
  EXPECT_THAT(r.out, HasSubstr("sim {\n    scenario: \"messy_indoor\"\n    seed: 1\n  }"));
  std::filesystem::remove_all(dir);
}

TEST(DaemonStartupTest, ALidarUriBecomesTypedOptionsHeldToTheirRules) {
  const std::string dir = testing::MakeTempDir();
  auto r = RunCommand({BinaryPath("legd"), "--print_config",
                       "--lidar=sick://10.0.0.3?dialect=a&data_timeout_ms=500"},
                      dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("lidar_uri: \"\""));
  EXPECT_THAT(r.out, HasSubstr("host: \"10.0.0.3\""));
  EXPECT_THAT(r.out, HasSubstr("dialect: SICK_DIALECT_COLA_A"));
  EXPECT_THAT(r.out, HasSubstr("data_timeout_ms: 500"));
  EXPECT_THAT(r.out, HasSubstr("login_level: 3"));
  // A value out of its rule's range names the typed field.
  r = RunCommand({BinaryPath("legd"), "--print_config", "--lidar=hokuyo://10.0.0.4?cluster=100"},
                 dir);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, HasSubstr("source.hokuyo.cluster"));
  // The typed form in a file, and both forms at once.
  const std::string typed = dir + "/typed.textproto";
  std::ofstream(typed) << "source { r2000 { host: \"10.0.0.9\" scan_frequency_hz: 20 } }\n";
  r = RunCommand({BinaryPath("legd"), "--print_config", "--config=" + typed}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("scan_frequency_hz: 20"));
  EXPECT_THAT(r.out, HasSubstr("transport: R2000_TRANSPORT_TCP"));
  const std::string typed_printed = r.out;
  const std::string both = dir + "/both.textproto";
  std::ofstream(both) << "source { lidar_uri: \"sim://crossing\" r2000 { host: \"10.0.0.9\" } }\n";
  r = RunCommand({BinaryPath("legd"), "--print_config", "--config=" + both}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.err, HasSubstr("not both"));
  // What --print_config writes loads again, and prints the same.
  const std::string printed = dir + "/printed.textproto";
  std::ofstream(printed) << typed_printed;
  const auto again = RunCommand({BinaryPath("legd"), "--print_config", "--config=" + printed}, dir);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, typed_printed);
  // --lidar wins over the file's typed source.
  r = RunCommand({BinaryPath("legd"), "--print_config", "--config=" + typed, "--lidar=none"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("r2000 {")));
  std::filesystem::remove_all(dir);
}

TEST(LegctlTest, UnreachableDaemonGivesOneLineAndNonZero) {
  const std::string dir = testing::MakeTempDir();
  // Port 1 on loopback: nothing listens there.
  const auto r = RunCommand(
      {BinaryPath("legctl"), "--address=127.0.0.1:1", "--timeout_seconds=1", "status"}, dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("unreachable"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const auto usage = RunCommand({BinaryPath("legctl"), "frobnicate"}, dir);
  EXPECT_EQ(usage.exit_code, 2);
  // With --json the failure is also an object on stdout, its code gRPC's.
  const auto json = RunCommand(
      {BinaryPath("legctl"), "--json", "--address=127.0.0.1:1", "--timeout_seconds=1", "status"},
      dir);
  EXPECT_EQ(json.exit_code, 3);
  // Which of the two depends on when gRPC gives up connecting.
  EXPECT_THAT(json.out, ::testing::AnyOf(HasSubstr("{\"error\":{\"code\":\"UNAVAILABLE\""),
                                         HasSubstr("{\"error\":{\"code\":\"DEADLINE_EXCEEDED\"")));
  const auto json_usage = RunCommand({BinaryPath("legctl"), "--json", "frobnicate"}, dir);
  EXPECT_EQ(json_usage.exit_code, 2);
  EXPECT_THAT(json_usage.out, HasSubstr("\"code\":\"INVALID_ARGUMENT\""));
  std::filesystem::remove_all(dir);
}

TEST(LegctlTest, SaysItsVersionAndPrintsACompletionScriptWithEveryFlag) {
  const std::string dir = testing::MakeTempDir();
  const auto version = RunCommand({BinaryPath("legctl"), "--version"}, dir);
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_THAT(version.out, ::testing::StartsWith("legctl "));
  const auto script = RunCommand({BinaryPath("legctl"), "completion", "bash"}, dir);
  EXPECT_EQ(script.exit_code, 0) << script.err;
  for (const char* word : {"complete -F _legctl_complete legctl",
                           "--address=", "--token_file=", "--max_rate_hz=", "--json", "--legs_only",
                           "--version", "scans clusters tracks target setpoints"}) {
    EXPECT_THAT(script.out, HasSubstr(word));
  }
  EXPECT_THAT(script.out, ::testing::Not(HasSubstr("--flagfile")))
      << "absl's own flags are not legctl's";
  EXPECT_EQ(RunCommand({BinaryPath("legctl"), "completion", "bash"}, dir).out, script.out)
      << "the same every run";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd
