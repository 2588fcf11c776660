// The motion loop under load: a real legd drives the RoboClaw emulator (a
// pty) from the R2000 emulator (loopback) rendering a person pacing in
// front, while N clients stream StreamVelocitySetpoints and a browser-like
// client watches the live view (its page's secret, a stream ticket, the
// WebSocket). Prints, for each N:
//  - the motion loop's period, p50 and p99 (the daemon's
//    legd_motion_loop_period_seconds histogram over the run, interpolated
//    within its buckets as Prometheus' histogram_quantile does);
//  - e-stop to zero on the wire: from the EmergencyStop RPC being sent to
//    the emulator holding a zero command, sampled every 100 us, over
//    --stops stops made while the robot moves (median, p99, worst);
//  - the EmergencyStop RPC's own round trip (it returns once the zero is
//    written).
//
//   legd-motion-load [--subscribers=0,256] [--stops=40] [--settle_seconds=3]

#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "bench/daemon_probe.h"
#include "client/legd_client.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "drivers/roboclaw/roboclaw_emulator.h"
#include "legd/v1/following_service.grpc.pb.h"
#include "nlohmann/json.hpp"
#include "sim/scenario_loader.h"
#include "sim/sim_scene.h"
#include "tests/testing/daemon_process.h"
#include "tests/testing/http_request.h"
#include "tests/testing/metrics_text.h"
#include "tests/testing/pacing_scenario.h"
#include "tests/testing/subprocess.h"
#include "tests/testing/web_socket_client.h"

ABSL_FLAG(std::vector<std::string>, subscribers, std::vector<std::string>({"0", "256"}),
          "Numbers of StreamVelocitySetpoints clients, one run each");
ABSL_FLAG(int, stops, 40, "E-stops per run, each made while the wheels turn");
ABSL_FLAG(double, settle_seconds, 3, "Streaming before the first stop");
ABSL_FLAG(bool, no_motors, false,
          "Run legd with --motors=none (the loop's period without serial round trips; no e-stop "
          "figures)");

namespace legd {
namespace {

using bench::HistogramQuantile;
using bench::OpenLiveView;
using bench::Quantile;
using bench::WebAddress;

bool Moving(const roboclaw::RoboClawEmulator& m) {
  const auto w = m.wheels();
  return w.last_commanded_qpps[0] != 0 || w.last_commanded_qpps[1] != 0;
}

// The emulators stand for hardware, which answers whatever the host's load:
// their threads run at real-time priority where the bench may (root), so
// the figures are the daemon's, not the emulators' waiting for a core.
// Threads inherit the policy of the thread that creates them; the stream
// clients are created after it is dropped again.
void EmulatorsRealtime(bool on) {
  sched_param p{};
  p.sched_priority = on ? 60 : 0;
  if (pthread_setschedparam(pthread_self(), on ? SCHED_FIFO : SCHED_OTHER, &p) != 0 && on) {
    std::fprintf(stderr, "note: emulators at normal priority (no CAP_SYS_NICE)\n");
  }
}

int RunOnce(int subscribers) {
  const std::string dir = testing::MakeTempDir();
  EmulatorsRealtime(true);
  auto scenario = sim::ParseScenario(testing::kPacingScenario, "load");
  if (!scenario.ok())
    return std::fprintf(stderr, "%s\n", std::string(scenario.status().message()).c_str()), 1;
  r2000::R2000Emulator::Options lo;
  lo.scene = std::make_shared<sim::SimScene>(*scenario, 1);
  auto lidar = r2000::R2000Emulator::Start(lo);
  auto motors = roboclaw::RoboClawEmulator::Start(0x80, dir + "/roboclaw-by-id");
  EmulatorsRealtime(false);
  if (!lidar.ok() || !motors.ok()) return std::fprintf(stderr, "emulators did not start\n"), 1;
  const std::string cfg = dir + "/legd.textproto";
  std::ofstream(cfg)
      << "following { enabled_on_start: true lock { lock_on_start: LOCK_ON_START_NEAREST } }\n"
         "server { max_streams_per_connection: 1024 web_address: \"127.0.0.1:0\" foxglove_address: "
         "\"127.0.0.1:0\" }\n";
  auto daemon = testing::DaemonProcess::Start(
      dir, {"--config=" + cfg,
            absl::StrCat("--lidar=r2000://127.0.0.1:", (*lidar)->http_port(),
                         "?scan_frequency_hz=20&samples_per_scan=900"),
            absl::GetFlag(FLAGS_no_motors) ? std::string("--motors=none")
                                           : "--motors=roboclaw://" + (*motors)->device()});
  if (!daemon.ok())
    return std::fprintf(stderr, "legd: %s\n", std::string(daemon.status().message()).c_str()), 1;
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> frames{0};
  std::vector<std::thread> clients;
  // A few clients share each channel, as a dashboard's tabs would.
  for (int i = 0; i < subscribers; ++i) {
    clients.emplace_back([&] {
      client::LegdClient c((*daemon)->grpc_address(), absl::Seconds(5));
      while (!stop) {
        (void)c.WatchVelocitySetpoints(
            {},
            [&](const v1::VelocitySetpoint&) {
              ++frames;
              return !stop;
            },
            absl::Seconds(2));
      }
    });
  }
  client::LegdClient control((*daemon)->grpc_address(), absl::Seconds(5));
  std::atomic<uint64_t> view_frames{0};
  clients.push_back(OpenLiveView(WebAddress(&control), &stop, &view_frames));
  absl::SleepFor(absl::Seconds(absl::GetFlag(FLAGS_settle_seconds)));
  auto before = testing::ScrapeMetrics((*daemon)->metrics_address());
  std::vector<double> to_zero_ms, rpc_ms;
  int made = 0;
  const int stops = absl::GetFlag(FLAGS_no_motors) ? 0 : absl::GetFlag(FLAGS_stops);
  if (stops == 0) absl::SleepFor(absl::Seconds(10));
  for (int k = 0; k < stops * 3 && made < stops; ++k) {
    (void)control.ClearEmergencyStop();
    // Wait (bounded) for the wheels to turn again.
    const absl::Time until = absl::Now() + absl::Seconds(3);
    while (!Moving(**motors) && absl::Now() < until) absl::SleepFor(absl::Milliseconds(1));
    if (!Moving(**motors)) continue;
    absl::SleepFor(absl::Milliseconds(37 * (k % 7)));  // anywhere in the loop's tick
    std::atomic<bool> rpc_done{false};
    const absl::Time sent = absl::Now();
    absl::Time returned;
    std::thread rpc([&] {
      (void)control.EmergencyStop("load test");
      returned = absl::Now();
      rpc_done = true;
    });
    absl::Time zero = absl::InfiniteFuture();
    while (absl::Now() < sent + absl::Seconds(2)) {
      if (!Moving(**motors)) {
        zero = absl::Now();
        break;
      }
      absl::SleepFor(absl::Microseconds(100));
    }
    rpc.join();
    if (zero == absl::InfiniteFuture()) {
      std::fprintf(stderr, "stop %d: no zero on the wire within 2 s\n", made);
      continue;
    }
    to_zero_ms.push_back(absl::ToDoubleMilliseconds(zero - sent));
    rpc_ms.push_back(absl::ToDoubleMilliseconds(returned - sent));
    ++made;
  }
  auto after = testing::ScrapeMetrics((*daemon)->metrics_address());
  bench::EndRun(&stop, &clients, daemon->get(), dir);
  if (!before.ok() || !after.ok()) return std::fprintf(stderr, "metrics scrape failed\n"), 1;
  const std::string loop = "legd_motion_loop_period_seconds";
  std::printf(
      "%4d subscribers: %8llu frames, live view %llu frames | loop period p50 %.2f ms p99 %.2f ms "
      "| e-stop to zero on the wire "
      "median %.2f ms p99 %.2f ms max %.2f ms (%d stops) | EmergencyStop RPC median %.2f ms max "
      "%.2f ms\n",
      subscribers, static_cast<unsigned long long>(frames.load()),
      static_cast<unsigned long long>(view_frames.load()),
      1000 * HistogramQuantile(*before, *after, loop, 0.5),
      1000 * HistogramQuantile(*before, *after, loop, 0.99), Quantile(to_zero_ms, 0.5),
      Quantile(to_zero_ms, 0.99), Quantile(to_zero_ms, 1.0), made, Quantile(rpc_ms, 0.5),
      Quantile(rpc_ms, 1.0));
  std::fflush(stdout);
  return made > 0 || stops == 0 ? 0 : 1;
}

}  // namespace
}  // namespace legd

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  return legd::bench::RunForEachCount(absl::GetFlag(FLAGS_subscribers), legd::RunOnce);
}
