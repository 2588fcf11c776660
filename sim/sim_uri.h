#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "legd/v1/scenario.pb.h"

namespace legd::sim {

// sim://SCENARIO[?seed=N&duration_s=D&samples_per_scan=S&scan_frequency_hz=F]:
// a built-in scenario's name or a scenario file's path, the seed (default
// 1), for legd-eval how long to run (default: the scenario's
// duration_s), and the simulated laser's beams per turn and turns per
// second in place of the scenario's (checked by the same rules: an R2000
// model takes only the R2000's settings).
struct SimUri {
  std::string scenario_name;
  v1::Scenario scenario;  // loaded and validated
  uint32_t seed = 1;
  double duration_s = 0;
};

// Parses and loads; unknown keys and bad values are INVALID_ARGUMENT.
absl::StatusOr<SimUri> LoadSimUri(const std::string& uri);

}  // namespace legd::sim
