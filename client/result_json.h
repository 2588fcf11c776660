#pragma once

#include <string>

#include "absl/status/status.h"
#include "nlohmann/json.hpp"

namespace legd::client {

// What `legctl --json` prints for a command that has no message of its own
// to print (health, follow, estop): `fields` as one line of JSON, in the
// order given. Bytes that are not UTF-8 are replaced, never thrown on.
std::string ResultJson(const nlohmann::ordered_json& fields);

// What `legctl --json` prints on stdout for a failed call, beside the text
// on stderr: {"error": {"code": "NOT_FOUND", "message": "..."}}, the code
// as gRPC names it, so scripts branch on it rather than on the message.
std::string ErrorJson(const absl::Status& status);

}  // namespace legd::client
