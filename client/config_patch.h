#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/daemon.pb.h"

namespace legd::client {

// `legctl config set PATH=VALUE ...` as a Daemon.UpdateConfig request: each
// PATH a field path in DaemonConfig ("following.controller.max_linear_mps"),
// each VALUE in text format (a number, true/false, an enum name; a string
// with or without quotes). INVALID_ARGUMENT naming the assignment that does
// not parse.
absl::StatusOr<v1::UpdateConfigRequest> ParseConfigAssignments(
    const std::vector<std::string>& assignments);

// `legctl config get [PATH]`: the config, or only what lies at PATH, in
// text format. INVALID_ARGUMENT for a path that is not a field.
absl::StatusOr<std::string> ConfigText(const v1::DaemonConfig& config, const std::string& path);

}  // namespace legd::client
