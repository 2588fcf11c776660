#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "legd/v1/daemon.pb.h"

namespace legd::rpc {

// What Daemon.StartRecording and StopRecording need from the daemon.
// Injected, so the handlers are tested against a fake.
class RecordingControlInterface {
 public:
  virtual ~RecordingControlInterface() = default;
  // A recording to `path` (checked by the handler: absolute, .mcap) with
  // the config's other recording settings.
  virtual absl::StatusOr<v1::RecordingStatus> StartRecording(const std::string& path) = 0;
  virtual v1::RecordingStatus StopRecording() = 0;
};

}  // namespace legd::rpc
