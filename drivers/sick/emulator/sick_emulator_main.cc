// sick-emulator: an emulated SICK TiM/LMS on this machine (CoLa-A or
// CoLa-B over TCP), so that the SICK driver can be tried without hardware.
// It sees the R2000 emulator's static room, or with --scenario the people
// of a simulated scenario around a robot that stands still.

#include <cstdio>
#include <fstream>
#include <iostream>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "base/termination_signals.h"
#include "drivers/sick/emulator/sick_emulator.h"
#include "sim/sim_scene.h"
#include "sim/sim_uri.h"

ABSL_FLAG(std::string, host, "127.0.0.1", "Address to listen on");
ABSL_FLAG(int, port, 0,
          "TCP port (devices use 2111 for CoLa-A, 2112 for CoLa-B; 0 picks a free one)");
ABSL_FLAG(std::string, dialect, "b", "a (CoLa-A, ASCII) or b (CoLa-B, binary)");
ABSL_FLAG(std::string, model, "tim571", "tim571, lms111 or lms511");
ABSL_FLAG(std::string, faults, "",
          "Faults to inject: "
          "stall,split_writes,garbage=P,bad_checksum=P,drop=P,device_error,refuse_login,"
          "timestamp_offset_us=N");
ABSL_FLAG(bool, require_login, false, "sWN and LMCstartmeas/LMCstopmeas need SetAccessMode first");
ABSL_FLAG(int, seed, 1, "Seed for fault injection");
ABSL_FLAG(std::string, ready_file, "", "Once listening, write {\"port\": N} here");
ABSL_FLAG(std::string, scenario, "",
          "Serve a simulated scenario (as in sim://) instead of the static room");

namespace {

int Fail(const std::string& what) {
  std::cerr << "sick-emulator: " << what << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("Emulated SICK TiM/LMS (SOPAS CoLa-A or CoLa-B over TCP)");
  absl::ParseCommandLine(argc, argv);
  legd::sick::SickEmulator::Options o;
  o.host = absl::GetFlag(FLAGS_host);
  const int port = absl::GetFlag(FLAGS_port);
  if (!(port >= 0 && port <= 65535)) return Fail(absl::StrCat("--port ", port, " is not a port"));
  o.port = static_cast<uint16_t>(port);
  const std::string dialect = absl::GetFlag(FLAGS_dialect);
  if (dialect != "a" && dialect != "b") return Fail("--dialect must be a or b");
  o.dialect = dialect == "a" ? legd::sick::Dialect::kColaA : legd::sick::Dialect::kColaB;
  auto model = legd::sick::SickModelByName(absl::GetFlag(FLAGS_model));
  if (!model.ok()) return Fail(absl::StrCat("--model: ", model.status().message()));
  o.model = *model;
  auto faults = legd::sick::ParseSickEmulatorFaults(absl::GetFlag(FLAGS_faults));
  if (!faults.ok()) return Fail(absl::StrCat("--faults: ", faults.status().message()));
  o.faults = *faults;
  o.require_login = absl::GetFlag(FLAGS_require_login);
  o.seed = static_cast<uint32_t>(absl::GetFlag(FLAGS_seed));
  if (const std::string scenario = absl::GetFlag(FLAGS_scenario); !scenario.empty()) {
    auto uri = legd::sim::LoadSimUri(absl::StrCat("sim://", scenario));
    if (!uri.ok()) return Fail(absl::StrCat("--scenario: ", uri.status().message()));
    o.scene = std::make_shared<legd::sim::SimScene>(uri->scenario, uri->seed);
  }
  legd::BlockTerminationSignals();
  auto emulator = legd::sick::SickEmulator::Start(o);
  if (!emulator.ok()) {
    std::cerr << "sick-emulator: " << emulator.status().message() << "\n";
    return 3;
  }
  std::cout << "sick-emulator: " << o.model.device_type << " speaking "
            << legd::sick::DialectName(o.dialect) << " on " << o.host << ":" << (*emulator)->port()
            << std::endl;
  if (const std::string ready = absl::GetFlag(FLAGS_ready_file); !ready.empty()) {
    std::ofstream(ready + ".tmp") << "{\"port\": " << (*emulator)->port() << "}\n";
    std::rename((ready + ".tmp").c_str(), ready.c_str());
  }
  legd::WaitForTerminationSignal();
  const auto stats = (*emulator)->stats();
  std::cout << "sick-emulator: stopping after " << stats.scans << " scans, " << stats.scan_telegrams
            << " scan telegrams sent, " << stats.requests << " requests" << std::endl;
  return 0;
}
