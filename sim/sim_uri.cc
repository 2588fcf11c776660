#include "sim/sim_uri.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/source_uri.h"
#include "base/status_macros.h"
#include "sim/scenario_loader.h"

namespace legd::sim {

absl::StatusOr<SimUri> LoadSimUri(const std::string& text) {
  ASSIGN_OR_RETURN(auto uri, ParseSourceUri(text));
  if (uri.scheme != "sim") {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a sim:// URI"));
  }
  if (uri.path.empty())
    return absl::InvalidArgumentError("sim:// needs a scenario: sim://SCENARIO");
  if (auto s = CheckUriKeys(uri, {"seed", "duration_s", "samples_per_scan", "scan_frequency_hz"});
      !s.ok()) {
    return s;
  }
  SimUri out;
  out.scenario_name = uri.path;
  ASSIGN_OR_RETURN(auto scenario, LoadScenario(uri.path));
  out.scenario = std::move(scenario);
  if (const auto it = uri.params.find("seed"); it != uri.params.end()) {
    if (!absl::SimpleAtoi(it->second, &out.seed)) {
      return absl::InvalidArgumentError(
          absl::StrCat("seed=", it->second, " must be a 32-bit unsigned integer"));
    }
  }
  // Another laser for the same scene, checked as the scenario's own would be.
  auto* lidar = out.scenario.mutable_lidar();
  ASSIGN_OR_RETURN(auto samples,
                   IntParam(uri, "samples_per_scan", lidar->samples_per_scan(), 1, 1000000));
  ASSIGN_OR_RETURN(auto rate,
                   IntParam(uri, "scan_frequency_hz", lidar->scan_frequency_hz(), 1, 1000));
  if (samples != lidar->samples_per_scan() || rate != lidar->scan_frequency_hz()) {
    lidar->set_samples_per_scan(static_cast<int32_t>(samples));
    lidar->set_scan_frequency_hz(static_cast<int32_t>(rate));
    RETURN_IF_ERROR(CheckScenario(out.scenario, text));
  }
  ASSIGN_OR_RETURN(auto duration, PositiveParam(uri, "duration_s", out.scenario.duration_s()));
  out.duration_s = duration;
  return out;
}

}  // namespace legd::sim
