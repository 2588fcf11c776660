#pragma once

#include "absl/status/statusor.h"
#include "legd/v1/daemon.pb.h"

namespace legd::rpc {

// What Daemon.UpdateConfig needs from the daemon: the update checked,
// merged and applied between two scans (LegdApp::UpdateConfig).
class ConfigControlInterface {
 public:
  virtual ~ConfigControlInterface() = default;
  virtual absl::StatusOr<v1::UpdateConfigResponse> UpdateConfig(
      const v1::UpdateConfigRequest& request) = 0;
};

}  // namespace legd::rpc
