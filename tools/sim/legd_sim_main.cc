// legd-sim: runs a simulated scenario in simulated time and exports it as a
// ROS 1 bag laid out like the leg_tracker_benchmarks bags.
//   legd-sim --scenario=messy_indoor --seed=7 --duration_seconds=60 --bag=messy.bag
//   legd-sim --list

#include <iostream>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "drivers/bag/bag_writer.h"
#include "sim/scenario_loader.h"
#include "sim/sim_uri.h"
#include "tools/eval/sim_dataset.h"

ABSL_FLAG(std::string, scenario, "messy_indoor", "A built-in scenario's name or a scenario file");
ABSL_FLAG(uint32_t, seed, 1, "Seed: the same seed gives the same run");
ABSL_FLAG(double, duration_seconds, 0, "Simulated seconds (0: the scenario's duration_s)");
ABSL_FLAG(std::string, bag, "", "Write the run here as a ROS 1 bag");
ABSL_FLAG(bool, list, false, "List the built-in scenarios and exit");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("legd-sim: export a simulated scenario as a ROS 1 bag");
  absl::ParseCommandLine(argc, argv);
  if (absl::GetFlag(FLAGS_list)) {
    for (const auto& n : legd::sim::BuiltInScenarioNames()) {
      auto s = legd::sim::LoadScenario(n);
      std::cout << n << "\t" << (s.ok() ? s->description() : std::string(s.status().message()))
                << "\n";
    }
    return 0;
  }
  std::string uri =
      absl::StrCat("sim://", absl::GetFlag(FLAGS_scenario), "?seed=", absl::GetFlag(FLAGS_seed));
  if (absl::GetFlag(FLAGS_duration_seconds) != 0) {
    absl::StrAppend(&uri, "&duration_s=", absl::GetFlag(FLAGS_duration_seconds));
  }
  auto sim = legd::sim::LoadSimUri(uri);
  if (!sim.ok()) {
    std::cerr << "legd-sim: " << sim.status().message() << "\n";
    return 2;
  }
  const std::string path = absl::GetFlag(FLAGS_bag);
  if (path.empty()) {
    std::cerr << "legd-sim: --bag=PATH is required (or --list)\n";
    return 2;
  }
  std::cerr << "legd-sim: simulating " << sim->scenario_name << " (seed " << sim->seed << ", "
            << sim->duration_s << " s)\n";
  const auto ds = legd::eval::SimulateDataset(*sim);
  auto writer =
      legd::bag::AnnotatedBagWriter::Open(path, 1.0 / sim->scenario.lidar().scan_frequency_hz());
  if (!writer.ok()) {
    std::cerr << "legd-sim: " << writer.status().message() << "\n";
    return 1;
  }
  for (size_t i = 0; i < ds.frames.size(); ++i) {
    if (auto s = (*writer)->Write(ds.frames[i]); !s.ok()) {
      std::cerr << "legd-sim: " << s.message() << "\n";
      return 1;
    }
    if ((i + 1) % 500 == 0 || i + 1 == ds.frames.size()) {
      std::cerr << "legd-sim: " << i + 1 << "/" << ds.frames.size() << " scans written\n";
    }
  }
  if (auto s = (*writer)->Close(); !s.ok()) {
    std::cerr << "legd-sim: " << s.message() << "\n";
    return 1;
  }
  std::cout << path << ": " << ds.frames.size() << " scans, " << ds.ground_truth_records
            << " ground-truth people\n";
  return 0;
}
