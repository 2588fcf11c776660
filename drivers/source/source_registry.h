#pragma once

#include <functional>
#include <map>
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
#include "legd/v1/config.pb.h"

namespace legd::source {

// What the sources of one daemon share, by key: the simulated world that
// several simulated LiDARs scan. Used while the sources are created, on one
// thread.
class SourceSharing {
 public:
  // The object under `key`, made by `make` the first time.
  template <typename T>
  std::shared_ptr<T> Get(const std::string& key, const std::function<std::shared_ptr<T>()>& make) {
    auto& slot = objects_[key];
    if (slot == nullptr) slot = make();
    return std::static_pointer_cast<T>(slot);
  }

 private:
  std::map<std::string, std::shared_ptr<void>> objects_;
};

// What a source kind gets from the daemon to build one source.
struct SourceContext {
  const Clock* clock = nullptr;          // outlives the source
  metrics::Registry* metrics = nullptr;  // outlives the source
  ScanSourceInterface::FrameCallback on_frame;
  ScanSourceInterface::StateCallback on_state;
  // Where the configuration mounts the sensor on the robot's base.
  Rigid2 sensor_on_base;
  // The sensor's name on a robot with several (source.sensors), "" with one:
  // the `sensor` label of its legd_lidar_* metrics.
  std::string sensor;
  // Null: the source shares nothing.
  SourceSharing* sharing = nullptr;
};

// The labels of a source's own metrics: {sensor: NAME} on a robot with
// several LiDARs, none with one.
inline metrics::Labels SensorLabels(const SourceContext& context) {
  if (context.sensor.empty()) return {};
  return {{"sensor", context.sensor}};
}

// One scan-source kind: its URI scheme, the oneof case of its typed options
// in SourceConfig (source.sick, ...), how its URI's short form becomes those
// options, and how they become a source.
struct SourceKind {
  std::string scheme;  // "sick"
  std::string form;    // "sick://HOST[:PORT][?...]", for messages
  v1::SourceConfig::LidarCase config_case = v1::SourceConfig::LIDAR_NOT_SET;
  // Fills this kind's options in `config` from `uri`: the path and the
  // parameters' types (SetFieldsFromUriParams); ranges are the schema's
  // rules, checked with the whole config. INVALID_ARGUMENT naming the key.
  std::function<absl::Status(const SourceUri& uri, v1::SourceConfig* config)> parse;
  // A source from the options (validated). INVALID_ARGUMENT for options
  // that pass the rules but not the kind's cross-field checks, NOT_FOUND for
  // a file that is not there. A device that does not answer yet is no
  // error: its source keeps trying once started.
  std::function<absl::StatusOr<std::unique_ptr<ScanSourceInterface>>(const v1::SourceConfig& config,
                                                                     SourceContext context)>
      create;
};

// A kind whose options are the message `Config` at one field of the
// SourceConfig oneof (`mutable_field`, `field`): `from_uri` gives them from
// a URI, `create` a source from them.
template <typename Config>
SourceKind TypedSourceKind(
    std::string scheme, std::string form, v1::SourceConfig::LidarCase config_case,
    Config* (v1::SourceConfig::*mutable_field)(), const Config& (v1::SourceConfig::*field)() const,
    std::function<absl::StatusOr<Config>(const SourceUri& uri)> from_uri,
    std::function<absl::StatusOr<std::unique_ptr<ScanSourceInterface>>(const Config& config,
                                                                       SourceContext context)>
        create) {
  SourceKind k;
  k.scheme = std::move(scheme);
  k.form = std::move(form);
  k.config_case = config_case;
  k.parse = [from_uri, mutable_field](const SourceUri& uri,
                                      v1::SourceConfig* config) -> absl::Status {
    auto c = from_uri(uri);
    if (!c.ok()) return c.status();
    *(config->*mutable_field)() = *std::move(c);
    return absl::OkStatus();
  };
  k.create = [create, field](const v1::SourceConfig& config, SourceContext context) {
    return create((config.*field)(), std::move(context));
  };
  return k;
}

// The scan-source kinds. The daemon turns --lidar's URI into typed options
// with ParseUri and builds the source with Create; it never knows the kinds
// (drivers/builtin registers them).
class SourceRegistry {
 public:
  // ALREADY_EXISTS for a scheme or config case registered twice (a
  // programming error).
  absl::Status Register(SourceKind kind);

  // Sets `config`'s `lidar` from `uri` ("" and "none": no source, `lidar`
  // cleared). INVALID_ARGUMENT naming every registered form for an unknown
  // scheme.
  absl::Status ParseUri(const std::string& uri, v1::SourceConfig* config) const;

  // The source `config.lidar` names; null for none.
  absl::StatusOr<std::unique_ptr<ScanSourceInterface>> Create(const v1::SourceConfig& config,
                                                              SourceContext context) const;

  // The registered forms, by scheme.
  std::vector<std::string> Forms() const { return kinds_.Forms(); }

 private:
  KindRegistry<SourceKind, v1::SourceConfig::LidarCase> kinds_;
};

}  // namespace legd::source
