#pragma once

#include "absl/status/status.h"
#include "google/protobuf/message.h"

namespace legd {

// Checks every field of `message`, recursively, against the legd.v1.rules
// options in its schema (ranges, addresses, non-empty strings, specified
// enums). Unset optional fields are checked at their schema default, so a bad
// default cannot slip through; of a oneof, only the member that is set. The error names the full
// field path, e.g. "server.keepalive_time_s: 0 is below the minimum 1".
absl::Status ValidateConfig(const google::protobuf::Message& message);

// Sets every unset optional scalar field to its schema default and every
// unset message field to an empty message, recursively, so that printing the
// message shows the complete effective configuration.
void MaterializeDefaults(google::protobuf::Message* message);

}  // namespace legd
