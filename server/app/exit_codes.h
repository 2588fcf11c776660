#pragma once

#include "absl/status/status.h"

namespace legd::app {

// legd's exit codes, documented in docs/operations.md; supervisors and tests
// rely on them.
enum ExitCode : int {
  kExitOk = 0,
  kExitRuntimeError = 1,  // failed while running
  kExitConfigError = 2,   // bad flag, bad or missing config file
  kExitBindError = 3,     // a listen address is in use or unavailable
};

// Maps a start-up error to its exit code.
inline int ExitCodeFor(const absl::Status& status) {
  if (status.ok()) return kExitOk;
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kPermissionDenied:
      return kExitConfigError;
    case absl::StatusCode::kUnavailable:
      return kExitBindError;
    default:
      return kExitRuntimeError;
  }
}

}  // namespace legd::app
