#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "base/clock.h"
#include "base/kind_registry.h"
#include "base/metrics.h"
#include "base/rigid2.h"
#include "base/source_uri.h"
#include "drivers/source/scan_source.h"

namespace legd {

// What a source kind gets from the daemon to build one source.
struct SourceContext {
  const Clock* clock = nullptr;        // outlives the source
  metrics::Registry* metrics = nullptr;  // outlives the source
  ScanSourceInterface::FrameCallback on_frame;
  ScanSourceInterface::StateCallback on_state;
  // Where the configuration mounts the sensor on the robot's base.
  Rigid2 sensor_on_base;
};

// The scan-source kinds, each under its URI scheme ("r2000", "sick", ...).
// A kind parses and checks its URI and builds its source; the daemon looks
// the scheme up and never knows the kinds (drivers/builtin registers them).
class SourceRegistry {
 public:
  // INVALID_ARGUMENT for a URI the kind cannot take, NOT_FOUND for a file
  // it names that is not there. A device that does not answer yet is no
  // error: its source keeps trying once started.
  using Factory =
      std::function<absl::StatusOr<std::unique_ptr<ScanSourceInterface>>(const SourceUri& uri, SourceContext context)>;

  // `form` is the URI's shape for messages and --help, e.g.
  // "r2000://HOST[:PORT][?...]". A scheme registered twice is a programming
  // error (ALREADY_EXISTS).
  absl::Status Register(const std::string& scheme, std::string form, Factory factory) {
    return kinds_.Register(scheme, std::move(form), std::move(factory));
  }

  // INVALID_ARGUMENT naming every registered form for an unknown scheme.
  absl::StatusOr<std::unique_ptr<ScanSourceInterface>> Create(const SourceUri& uri, SourceContext context) const;

  // The registered forms, by scheme.
  std::vector<std::string> Forms() const { return kinds_.Forms(); }

 private:
  KindRegistry<Factory> kinds_;
};

}  // namespace legd
