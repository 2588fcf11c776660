#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/scenario.pb.h"

namespace legd::sim {

// The scenarios shipped in sim/scenarios/, compiled into the binaries so
// that sim://messy_indoor works from any directory.
std::vector<std::string> BuiltInScenarioNames();

// `name_or_path`: a built-in scenario's name, or a path to a text-format
// legd.v1.Scenario. Parsed strictly (unknown fields are errors, with
// file:line:column), defaults made explicit, then validated: the schema's
// field rules and the geometric checks (walls of non-zero length, polygons
// of >= 3 distinct vertices, paths of >= 2 distinct waypoints, a motion for
// every person, unique person ids, random-walk areas that contain their
// start, LiDAR settings the R2000 accepts). Errors are INVALID_ARGUMENT
// (NOT_FOUND for a missing file or unknown name) naming the field path.
absl::StatusOr<v1::Scenario> LoadScenario(const std::string& name_or_path);

// The checks of LoadScenario on a scenario with its defaults made explicit
// (for one changed after loading); `source` names it in messages.
absl::Status CheckScenario(const v1::Scenario& scenario, const std::string& source);

// The same from text; `source` names it in messages.
absl::StatusOr<v1::Scenario> ParseScenario(const std::string& text, const std::string& source);

}  // namespace legd::sim
