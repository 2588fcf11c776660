// legd: the leg-tracking daemon. Parses flags and the config, starts the
// parts, waits for SIGINT/SIGTERM and stops them in order.

#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/str_cat.h"
#include "base/heap_tuning.h"
#include "base/termination_signals.h"
#include "drivers/builtin/builtin_drivers.h"
#include "google/protobuf/text_format.h"
#include "legd/version.h"
#include "server/app/exit_codes.h"
#include "server/app/heartbeat.h"
#include "server/app/legd_app.h"
#include "server/app/motion_watchdog.h"
#include "server/app/systemd_notifier.h"
#include "server/common/logging.h"
#include "server/config/config_loader.h"

ABSL_FLAG(std::optional<std::string>, config, std::nullopt,
          "Text-format legd.v1.DaemonConfig file; without it, built-in defaults");
ABSL_FLAG(std::optional<std::string>, grpc_address, std::nullopt,
          "gRPC listen address host:port (default 127.0.0.1:50051, or the config's "
          "server.grpc_address); port 0 picks a free port");
ABSL_FLAG(std::optional<std::string>, metrics_address, std::nullopt,
          "Prometheus /metrics listen address host:port (default 127.0.0.1:9464, or the "
          "config's server.metrics_address)");
ABSL_FLAG(std::optional<std::string>, log_level, std::nullopt,
          "trace|debug|info|warn|error|off (default info, or the config's logging.level)");
ABSL_FLAG(
    std::optional<std::string>, lidar, std::nullopt,
    "Scan source: sim://SCENARIO[?seed=N], r2000://HOST[:PORT][?...], bag://PATH[?topic=&rate=], "
    "capture://FILE[?loop=&rate=] or none (default: the config's source.lidar_uri, "
    "sim://messy_indoor)");
ABSL_FLAG(std::optional<std::string>, motors, std::nullopt,
          "Wheel motors: auto (the simulated robot with a sim:// LiDAR, else none), sim, none or "
          "roboclaw:///dev/serial/by-id/usb-03eb_USB_Roboclaw_2x30A-if00?baud=115200&address=128 "
          "(default: the config's motors.uri)");
ABSL_FLAG(
    std::optional<std::string>, tls_cert_file, std::nullopt,
    "PEM certificate chain for gRPC over TLS (with --tls_key_file); the port then speaks TLS only");
ABSL_FLAG(std::optional<std::string>, tls_key_file, std::nullopt,
          "PEM private key for --tls_cert_file");
ABSL_FLAG(std::optional<std::string>, tls_client_ca_file, std::nullopt,
          "Mutual TLS: require client certificates signed by this PEM CA");
ABSL_FLAG(std::optional<std::string>, auth_token_file, std::nullopt,
          "File (mode 600) whose first line is the bearer token control RPCs need; without it, "
          "control RPCs are accepted from loopback only");
ABSL_FLAG(std::optional<std::string>, web_address, std::nullopt,
          "Live view in the browser, host:port (default 127.0.0.1:8080, or the config's "
          "server.web_address); none turns it off");
ABSL_FLAG(std::optional<std::string>, foxglove_address, std::nullopt,
          "Foxglove WebSocket live connection (foxglove.websocket.v1), host:port (default "
          "127.0.0.1:8765, or the "
          "config's server.foxglove_address); none or empty turns it off");
ABSL_FLAG(std::optional<std::string>, model_path, std::nullopt,
          "Leg model file for the config's classifier (default: the config's "
          "perception.classifier.model_path, "
          "else the model built in), e.g. one written by legd-train --adapt");
ABSL_FLAG(std::optional<std::string>, record, std::nullopt,
          "Record what legd computes to PATH.mcap (split files PATH_0.mcap, ...; the config's "
          "recording.*), "
          "from start-up until it stops; {time} in PATH stands for the start in UTC");
ABSL_FLAG(bool, print_config, false, "Print the complete effective config as text proto and exit");
ABSL_FLAG(std::string, ready_file, "",
          "Once serving, write the bound addresses here as JSON (for supervisors and tests "
          "that start legd on port 0)");

namespace {

bool WriteReadyFile(const std::string& path, const legd::app::LegdApp& app) {
  // Write then rename, so a reader never sees half a file.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "{\"grpc_address\": \"" << app.grpc_listen_address() << "\", \"metrics_address\": \""
        << app.metrics_listen_address() << "\", \"web_address\": \"" << app.web_listen_address()
        << "\", \"foxglove_address\": \"" << app.foxglove_listen_address()
        << "\", \"pid\": " << getpid() << "}\n";
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "legd: LiDAR leg detection, people tracking and person following daemon.\n"
      "Usage: legd [--config=FILE] [--lidar=URI] [--motors=URI] [--grpc_address=H:P] "
      "[--metrics_address=H:P] [--tls_cert_file=F --tls_key_file=F [--tls_client_ca_file=F]] "
      "[--auth_token_file=F] [--web_address=H:P] [--foxglove_address=H:P] [--model_path=F] "
      "[--record=PATH.mcap] [--log_level=L] [--print_config]");
  absl::FlagsUsageConfig usage_config;
  usage_config.version_string = [] {
    return absl::StrCat("legd ", legd::kVersion, " (", legd::kGitCommit, ")\n");
  };
  absl::SetFlagsUsageConfig(usage_config);
  // Before any thread exists, so every thread inherits the blocked mask.
  legd::BlockTerminationSignals();
  legd::KeepFreedHeapMemory();
  absl::ParseCommandLine(argc, argv);
  auto log = legd::common::GetLogger("legd");

  legd::config::DaemonConfigOverrides overrides;
  overrides.grpc_address = absl::GetFlag(FLAGS_grpc_address);
  overrides.metrics_address = absl::GetFlag(FLAGS_metrics_address);
  overrides.lidar_uri = absl::GetFlag(FLAGS_lidar);
  overrides.motors_uri = absl::GetFlag(FLAGS_motors);
  overrides.tls_cert_file = absl::GetFlag(FLAGS_tls_cert_file);
  overrides.tls_key_file = absl::GetFlag(FLAGS_tls_key_file);
  overrides.tls_client_ca_file = absl::GetFlag(FLAGS_tls_client_ca_file);
  overrides.auth_token_file = absl::GetFlag(FLAGS_auth_token_file);
  overrides.web_address = absl::GetFlag(FLAGS_web_address);
  overrides.foxglove_address = absl::GetFlag(FLAGS_foxglove_address);
  overrides.model_path = absl::GetFlag(FLAGS_model_path);
  overrides.record_path = absl::GetFlag(FLAGS_record);
  if (const auto level = absl::GetFlag(FLAGS_log_level)) {
    legd::v1::LogLevel parsed;
    if (auto s = legd::common::ParseLogLevel(*level, &parsed); !s.ok()) {
      std::cerr << "legd: --log_level: " << s.message() << "\n";
      return legd::app::kExitConfigError;
    }
    overrides.log_level = parsed;
  }
  const auto config_path = absl::GetFlag(FLAGS_config);
  auto config = legd::config::BuildDaemonConfig(
      config_path, overrides,
      {legd::builtin::ParseBuiltinSourceUri, legd::builtin::ParseBuiltinMotorUri});
  if (!config.ok()) {
    std::cerr << "legd: " << config.status().message() << "\n";
    return legd::app::ExitCodeFor(config.status());
  }
  if (absl::GetFlag(FLAGS_print_config)) {
    std::string text;
    google::protobuf::TextFormat::PrintToString(*config, &text);
    std::cout << text;
    return legd::app::kExitOk;
  }
  legd::common::SetLogLevel(config->logging().level());
  log->info("legd {} ({}) starting, config {}", legd::kVersion, legd::kGitCommit,
            config_path.value_or("<built-in defaults>"));

  legd::RealClock clock;
  // Under systemd (Type=notify, WatchdogSec=): readiness, status and the
  // watchdog fed from the motion loop. Elsewhere it does nothing.
  auto notifier = legd::app::SystemdNotifier::FromEnvironment();
  if (!notifier.ok()) {
    std::cerr << "legd: " << notifier.status().message() << "\n";
    return legd::app::kExitConfigError;
  }
  // Outlives the app, whose motion loop feeds it.
  std::optional<legd::app::MotionWatchdog> watchdog;
  std::function<void(legd::MonoTime)> motion_alive;
  if (const auto timeout = notifier->watchdog_timeout()) {
    watchdog.emplace(
        *timeout,
        [&notifier, log] {
          if (auto s = notifier->Watchdog(); !s.ok()) log->warn("{}", std::string(s.message()));
        },
        &clock);
    motion_alive = [&watchdog](legd::MonoTime now) { watchdog->Alive(now); };
    log->info("systemd watchdog: {} s, fed while the motion loop turns",
              absl::ToDoubleSeconds(*timeout));
  }
  auto app = legd::app::LegdApp::Start(*config, config_path.value_or(""), &clock, motion_alive);
  if (!app.ok()) {
    log->critical("cannot start: {}", std::string(app.status().message()));
    return legd::app::ExitCodeFor(app.status());
  }
  log->info("serving gRPC on {} and metrics on http://{}/metrics", (*app)->grpc_listen_address(),
            (*app)->metrics_listen_address());
  if (!(*app)->web_listen_address().empty()) {
    log->info("live view on http://{}/", (*app)->web_listen_address());
  }
  if (const std::string ready = absl::GetFlag(FLAGS_ready_file); !ready.empty()) {
    if (!WriteReadyFile(ready, **app)) {
      log->critical("cannot write --ready_file {}", ready);
      return legd::app::kExitRuntimeError;
    }
  }

  if (auto s = notifier->Ready(absl::StrCat("serving gRPC on ", (*app)->grpc_listen_address()));
      !s.ok()) {
    log->warn("{}", std::string(s.message()));
  }

  std::optional<legd::app::Heartbeat> heartbeat;
  if (const double period = config->heartbeat().period_s(); period > 0) {
    // The same line in `systemctl status legd`.
    heartbeat.emplace(
        absl::Seconds(period),
        [&app, &notifier] {
          std::string line = (*app)->HeartbeatLine();
          (void)notifier->Status(line);
          return line;
        },
        &std::cout, &clock);
  }

  const int sig = legd::WaitForTerminationSignal();
  log->info("received {}, shutting down", sig == SIGINT ? "SIGINT" : "SIGTERM");
  (void)notifier->Stopping();
  if (watchdog) watchdog->ShuttingDown();
  heartbeat.reset();
  (*app)->Stop();
  if (watchdog) watchdog->Stop();
  return legd::app::kExitOk;
}
