// hokuyo-emulator: an emulated Hokuyo UST-10LX or UTM-30LX-EW (SCIP 2.0
// over TCP) on this machine, so that the Hokuyo driver can be tried without
// hardware. It sees a static room, or with --scenario the people of a
// simulated scenario walking around a robot that stands still.

#include <cstdio>
#include <fstream>
#include <iostream>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "base/termination_signals.h"
#include "drivers/hokuyo/emulator/hokuyo_emulator.h"
#include "drivers/hokuyo/emulator/hokuyo_faults_flag.h"
#include "sim/sim_scene.h"
#include "sim/sim_uri.h"

ABSL_FLAG(std::string, host, "127.0.0.1", "Address the SCIP port binds to");
ABSL_FLAG(int, port, 0, "SCIP TCP port (the device uses 10940; 0 picks a free one)");
ABSL_FLAG(std::string, model, "UST-10LX", "UST-10LX or UTM-30LX-EW (their PP values)");
ABSL_FLAG(
    std::string, faults, "",
    "Faults to inject: split_writes,garbage=P,bad_checksum=P,error_status=P,error_code=XX,stall,"
    "timestamp_offset_ms=N");
ABSL_FLAG(int, seed, 1, "Seed for fault injection");
ABSL_FLAG(std::string, ready_file, "", "Once serving, write {\"port\": N} here");
ABSL_FLAG(std::string, scenario, "",
          "Serve a simulated scenario instead of the static room: a built-in name or "
          "SCENARIO?seed=N (as in sim://)");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("Emulated Hokuyo UST-10LX / UTM-30LX-EW (SCIP 2.0 over TCP)");
  absl::ParseCommandLine(argc, argv);
  auto faults = legd::hokuyo::ParseHokuyoFaults(absl::GetFlag(FLAGS_faults));
  if (!faults.ok()) {
    std::cerr << "hokuyo-emulator: --faults: " << faults.status().message() << "\n";
    return 2;
  }
  const int port = absl::GetFlag(FLAGS_port);
  if (!(port >= 0 && port <= 65535)) {
    std::cerr << "hokuyo-emulator: --port " << port << " is not a port\n";
    return 2;
  }
  legd::hokuyo::HokuyoEmulator::Options o;
  const std::string model = absl::GetFlag(FLAGS_model);
  if (model == "UTM-30LX-EW") {
    o.model = legd::hokuyo::HokuyoModel::kUtm30lxEw;
  } else if (model != "UST-10LX") {
    std::cerr << "hokuyo-emulator: --model " << model << " is not UST-10LX or UTM-30LX-EW\n";
    return 2;
  }
  legd::BlockTerminationSignals();
  o.host = absl::GetFlag(FLAGS_host);
  o.port = static_cast<uint16_t>(port);
  o.faults = *faults;
  o.seed = static_cast<uint32_t>(absl::GetFlag(FLAGS_seed));
  if (const std::string scenario = absl::GetFlag(FLAGS_scenario); !scenario.empty()) {
    auto uri = legd::sim::LoadSimUri(absl::StrCat("sim://", scenario));
    if (!uri.ok()) {
      std::cerr << "hokuyo-emulator: --scenario: " << uri.status().message() << "\n";
      return 2;
    }
    o.scene = std::make_shared<legd::sim::SimScene>(uri->scenario, uri->seed);
  }
  auto emulator = legd::hokuyo::HokuyoEmulator::Start(o);
  if (!emulator.ok()) {
    std::cerr << "hokuyo-emulator: " << emulator.status().message() << "\n";
    return 3;
  }
  std::cout << "hokuyo-emulator: " << model << " speaking SCIP 2.0 on " << o.host << ":"
            << (*emulator)->port() << std::endl;
  if (const std::string ready = absl::GetFlag(FLAGS_ready_file); !ready.empty()) {
    std::ofstream(ready + ".tmp") << "{\"port\": " << (*emulator)->port() << "}\n";
    std::rename((ready + ".tmp").c_str(), ready.c_str());
  }
  legd::WaitForTerminationSignal();
  const auto stats = (*emulator)->stats();
  std::cout << "hokuyo-emulator: stopping after " << stats.connections << " connections, "
            << stats.commands << " commands, " << stats.scans_sent << " scans sent" << std::endl;
  return 0;
}
