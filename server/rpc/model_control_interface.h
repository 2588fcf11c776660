#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "legd/v1/daemon.pb.h"

namespace legd::rpc {

// What Daemon.ReloadModel needs from the daemon. Injected, so the handler is
// tested in a real in-process server against a fake.
class ModelControlInterface {
 public:
  virtual ~ModelControlInterface() = default;
  // The classifier's model swapped between scans (ScanProcessor::ReloadModel),
  // and what runs after it.
  virtual absl::StatusOr<v1::ReloadModelResponse> ReloadModel(const std::string& path) = 0;
};

}  // namespace legd::rpc
