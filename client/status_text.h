#pragma once

#include <string>

#include "legd/v1/daemon.pb.h"

namespace legd::client {

// The human-readable form of GetStatus that `legctl status` prints.
std::string FormatStatus(const v1::GetStatusResponse& status);

// The same as one line of JSON (proto3 JSON mapping, field names as in
// the .proto).
std::string FormatStatusJson(const v1::GetStatusResponse& status);

}  // namespace legd::client
