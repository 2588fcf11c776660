#pragma once

#include "legd/v1/daemon.pb.h"

namespace legd::rpc {

// What the GetStatus handler needs from the daemon. Injected, so the handler
// is tested in a real in-process server against a fake.
class StatusProviderInterface {
 public:
  virtual ~StatusProviderInterface() = default;
  virtual v1::GetStatusResponse GetStatus() const = 0;
};

}  // namespace legd::rpc
