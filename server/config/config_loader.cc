#include "server/config/config_loader.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "proto/config_rules.h"
#include "server/config/sensor_config.h"

namespace legd::config {

absl::Status CheckRecording(const v1::RecordingConfig& recording) {
  if (!recording.path().empty() && !absl::EndsWith(recording.path(), ".mcap")) {
    return absl::InvalidArgumentError(
        absl::StrCat("recording.path \"", recording.path(), "\" must end in .mcap"));
  }
  // A split ends after the chunk that crosses its size, and its summary
  // follows: it can hold a chunk and a little more beyond split_size_bytes.
  constexpr uint64_t kSummaryMarginBytes = 64 << 10;
  const uint64_t largest_split =
      recording.split_size_bytes() + recording.chunk_size_bytes() + kSummaryMarginBytes;
  if (largest_split > recording.max_total_bytes()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "recording.max_total_bytes (", recording.max_total_bytes(), ") must hold one whole split: ",
        "split_size_bytes + chunk_size_bytes + 64 KiB = ", largest_split));
  }
  return absl::OkStatus();
}

absl::Status CheckServerSecurity(const v1::ServerConfig& server) {
  if (server.tls_cert_file().empty() != server.tls_key_file().empty()) {
    return absl::InvalidArgumentError(
        "server.tls_cert_file and server.tls_key_file go together: set both or neither");
  }
  if (!server.tls_client_ca_file().empty() && server.tls_cert_file().empty()) {
    return absl::InvalidArgumentError(
        "server.tls_client_ca_file (mutual TLS) needs server.tls_cert_file and "
        "server.tls_key_file");
  }
  for (const auto& [field, value] :
       {std::pair<const char*, const std::string&>{"web_address", server.web_address()},
        {"foxglove_address", server.foxglove_address()}}) {
    if (value.empty() || value == "none") continue;
    if (auto hp = ParseHostPort(value); !hp.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("server.", field, ": ", hp.status().message()));
    }
  }
  for (const std::string& origin : server.foxglove_allowed_origins()) {
    // Not "null" (what file:// pages and any site's sandboxed frames send).
    if (!absl::StartsWith(origin, "http://") && !absl::StartsWith(origin, "https://")) {
      return absl::InvalidArgumentError(
          absl::StrCat("server.foxglove_allowed_origins: '", origin,
                       "' is not a web origin (http[s]://host[:port], as a browser "
                       "sends it)"));
    }
  }
  if (server.require_token_for_streams() && server.auth_token_file().empty()) {
    return absl::InvalidArgumentError(
        "server.require_token_for_streams needs server.auth_token_file");
  }
  return absl::OkStatus();
}

namespace {

// `*uri` (the short form, `has_uri`: whether it was given) or the typed
// member of a oneof, into the typed member; the URI is cleared once spent.
// `field` names the URI's field in messages, `kinds` the oneof's.
template <typename Config>
absl::Status Resolve(const std::function<absl::Status(const std::string&, Config*)>& parse,
                     const char* field, const char* kinds, bool typed, bool has_uri,
                     std::string* uri, Config* config) {
  if (typed) {
    // An empty URI beside the typed form is what --print_config writes.
    if (has_uri && !uri->empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("give ", field, " or one typed ", kinds, ", not both"));
    }
  } else if (absl::Status s = parse(std::string(*uri), config);
             !s.ok()) {  // a copy: `uri` is in `config`
    return absl::Status(s.code(), absl::StrCat(field, ": ", s.message()));
  }
  uri->clear();
  return absl::OkStatus();
}

absl::Status ResolveDevices(const DeviceUriParsers& parsers, v1::DaemonConfig* config) {
  RETURN_IF_ERROR(ResolveSensors(parsers.source, config));
  if (parsers.source) {
    v1::SourceConfig* s = config->mutable_source();
    const bool has_uri = s->has_lidar_uri();
    if (auto st = Resolve(parsers.source, "source.lidar_uri",
                          "source (sim, r2000, sick, hokuyo, bag, capture, ingest)",
                          s->lidar_case() != v1::SourceConfig::LIDAR_NOT_SET, has_uri,
                          s->mutable_lidar_uri(), s);
        !st.ok()) {
      return st;
    }
  }
  if (parsers.motors) {
    v1::MotorsConfig* m = config->mutable_motors();
    const bool has_uri = m->has_uri();
    if (auto st = Resolve(parsers.motors, "motors.uri", "driver (automatic, sim, none, roboclaw)",
                          m->driver_case() != v1::MotorsConfig::DRIVER_NOT_SET, has_uri,
                          m->mutable_uri(), m);
        !st.ok()) {
      return st;
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status CheckDaemonConfig(const v1::DaemonConfig& config) {
  absl::Status s = ValidateConfig(config);
  if (s.ok()) s = CheckServerSecurity(config.server());
  if (s.ok()) s = CheckSensors(config);
  if (s.ok()) s = CheckRecording(config.recording());
  return s;
}

absl::StatusOr<v1::DaemonConfig> BuildDaemonConfig(const std::optional<std::string>& path,
                                                   const DaemonConfigOverrides& overrides,
                                                   const DeviceUriParsers& parsers) {
  v1::DaemonConfig config;
  if (path.has_value()) {
    RETURN_IF_ERROR(LoadTextConfigFile(*path, &config));
  }
  if (overrides.grpc_address) config.mutable_server()->set_grpc_address(*overrides.grpc_address);
  if (overrides.metrics_address) {
    config.mutable_server()->set_metrics_address(*overrides.metrics_address);
  }
  if (overrides.log_level) config.mutable_logging()->set_level(*overrides.log_level);
  if (overrides.lidar_uri) {  // the flag wins over the file's source of either form
    config.mutable_source()->clear_lidar();
    config.mutable_source()->clear_sensors();
    config.mutable_source()->set_lidar_uri(*overrides.lidar_uri);
  }
  if (overrides.motors_uri) {  // the flag wins over the file's driver of either form
    config.mutable_motors()->clear_driver();
    config.mutable_motors()->set_uri(*overrides.motors_uri);
  }
  auto* server = config.mutable_server();
  if (overrides.tls_cert_file) server->set_tls_cert_file(*overrides.tls_cert_file);
  if (overrides.tls_key_file) server->set_tls_key_file(*overrides.tls_key_file);
  if (overrides.tls_client_ca_file) server->set_tls_client_ca_file(*overrides.tls_client_ca_file);
  if (overrides.auth_token_file) server->set_auth_token_file(*overrides.auth_token_file);
  if (overrides.web_address) server->set_web_address(*overrides.web_address);
  if (overrides.foxglove_address) server->set_foxglove_address(*overrides.foxglove_address);
  if (overrides.model_path)
    config.mutable_perception()->mutable_classifier()->set_model_path(*overrides.model_path);
  if (overrides.record_path) config.mutable_recording()->set_path(*overrides.record_path);
  if (absl::Status s = ResolveDevices(parsers, &config); !s.ok()) {
    return absl::Status(
        s.code(), absl::StrCat(path.value_or("<defaults>"), ": invalid config: ", s.message()));
  }
  MaterializeDefaults(&config);
  // Each listed sensor is shown whole too (MaterializeDefaults leaves lists alone).
  for (v1::SensorConfig& sensor : *config.mutable_source()->mutable_sensors())
    MaterializeDefaults(&sensor);
  if (absl::Status s = CheckDaemonConfig(config); !s.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path.value_or("<defaults>"), ": invalid config: ", s.message()));
  }
  return config;
}

}  // namespace legd::config
