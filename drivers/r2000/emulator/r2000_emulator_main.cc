// r2000-emulator: an emulated Pepperl+Fuchs R2000 on this machine, so that
// `legd --lidar=r2000://127.0.0.1:PORT` can be tried without hardware. It
// sees a static room, or with --scenario the people of a simulated scenario
// walking around a robot that stands still (the binary links the simulator
// for that; the emulator library itself knows only its scene interface).

#include <csignal>
#include <fstream>
#include <iostream>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "base/termination_signals.h"
#include "drivers/r2000/emulator/emulator_faults_flag.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "sim/sim_scene.h"
#include "sim/sim_uri.h"

ABSL_FLAG(std::string, host, "127.0.0.1",
          "Address the HTTP command interface and TCP data bind to");
ABSL_FLAG(int, http_port, 0, "HTTP command port (the device uses 80; 0 picks a free one)");
ABSL_FLAG(std::string, faults, "",
          "Faults to inject: "
          "split_writes,garbage=P,udp_drop=P,udp_reorder=P,v100,stall,ignore_feeds,unreachable");
ABSL_FLAG(int, seed, 1, "Seed for fault injection");
ABSL_FLAG(std::string, ready_file, "", "Once serving, write {\"http_port\": N} here");
ABSL_FLAG(std::string, scenario, "",
          "Serve a simulated scenario instead of the static room: a built-in name or "
          "SCENARIO?seed=N (as in sim://)");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Emulated Pepperl+Fuchs R2000 (PFSDP over HTTP, scan data over TCP/UDP)");
  absl::ParseCommandLine(argc, argv);
  auto faults = legd::r2000::ParseEmulatorFaults(absl::GetFlag(FLAGS_faults));
  if (!faults.ok()) {
    std::cerr << "r2000-emulator: --faults: " << faults.status().message() << "\n";
    return 2;
  }
  const int port = absl::GetFlag(FLAGS_http_port);
  if (port < 0 || port > 65535) {
    std::cerr << "r2000-emulator: --http_port " << port << " is not a port\n";
    return 2;
  }
  legd::BlockTerminationSignals();
  legd::r2000::R2000Emulator::Options o;
  o.host = absl::GetFlag(FLAGS_host);
  o.http_port = static_cast<uint16_t>(port);
  o.faults = *faults;
  o.seed = static_cast<uint32_t>(absl::GetFlag(FLAGS_seed));
  if (const std::string scenario = absl::GetFlag(FLAGS_scenario); !scenario.empty()) {
    auto uri = legd::sim::LoadSimUri(absl::StrCat("sim://", scenario));
    if (!uri.ok()) {
      std::cerr << "r2000-emulator: --scenario: " << uri.status().message() << "\n";
      return 2;
    }
    o.scene = std::make_shared<legd::sim::SimScene>(uri->scenario, uri->seed);
  }
  auto emulator = legd::r2000::R2000Emulator::Start(o);
  if (!emulator.ok()) {
    std::cerr << "r2000-emulator: " << emulator.status().message() << "\n";
    return 3;
  }
  std::cout << "r2000-emulator: PFSDP on http://" << o.host << ":" << (*emulator)->http_port()
            << "/cmd/  (try: legd --lidar=r2000://" << o.host << ":" << (*emulator)->http_port()
            << ")" << std::endl;
  if (const std::string ready = absl::GetFlag(FLAGS_ready_file); !ready.empty()) {
    std::ofstream(ready + ".tmp") << "{\"http_port\": " << (*emulator)->http_port() << "}\n";
    std::rename((ready + ".tmp").c_str(), ready.c_str());
  }
  legd::WaitForTerminationSignal();
  const auto stats = (*emulator)->stats();
  std::cout << "r2000-emulator: stopping after " << stats.scans << " scans, " << stats.packets_sent
            << " packets sent, " << (*emulator)->open_handles() << " handles open" << std::endl;
  return 0;
}
