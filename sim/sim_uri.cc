#include "sim/sim_uri.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/source_uri.h"
#include "sim/scenario_loader.h"

namespace legd::sim {

absl::StatusOr<SimUri> LoadSimUri(const std::string& text) {
  auto uri = ParseSourceUri(text);
  if (!uri.ok()) return uri.status();
  if (uri->scheme != "sim") {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not a sim:// URI"));
  }
  if (uri->path.empty()) return absl::InvalidArgumentError("sim:// needs a scenario: sim://SCENARIO");
  if (auto s = CheckUriKeys(*uri, {"seed", "duration_seconds"}); !s.ok()) return s;
  SimUri out;
  out.scenario_name = uri->path;
  auto scenario = LoadScenario(uri->path);
  if (!scenario.ok()) return scenario.status();
  out.scenario = std::move(*scenario);
  if (const auto it = uri->params.find("seed"); it != uri->params.end()) {
    if (!absl::SimpleAtoi(it->second, &out.seed)) {
      return absl::InvalidArgumentError(absl::StrCat("seed=", it->second, " must be a 32-bit unsigned integer"));
    }
  }
  auto duration = PositiveParam(*uri, "duration_seconds", out.scenario.duration_seconds());
  if (!duration.ok()) return duration.status();
  out.duration_s = *duration;
  return out;
}

}  // namespace legd::sim
