#pragma once

#include <functional>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "legd/v1/config.pb.h"
#include "proto/text_config.h"  // callers of the daemon config load text too

namespace legd::config {

// Values given on the command line; each one, when present, wins over the file.
struct DaemonConfigOverrides {
  std::optional<std::string> grpc_address;
  std::optional<std::string> metrics_address;
  std::optional<v1::LogLevel> log_level;
  std::optional<std::string> lidar_uri;
  std::optional<std::string> motors_uri;
  std::optional<std::string> tls_cert_file;
  std::optional<std::string> tls_key_file;
  std::optional<std::string> tls_client_ca_file;
  std::optional<std::string> auth_token_file;
  std::optional<std::string> web_address;
  std::optional<std::string> foxglove_address;
  // perception.classifier.model_path (a model of the config's classifier kind)
  std::optional<std::string> model_path;
  // recording.path (--record)
  std::optional<std::string> record_path;
};

// Cross-field rules of a recording: a path ending in .mcap (or none), and
// a disk budget that holds a whole split (split_size_bytes, the chunk that
// crosses it, its summary), so deleting the older ones always keeps it.
absl::Status CheckRecording(const v1::RecordingConfig& recording);

// Cross-field rules of the server's security settings (TLS pairs, mutual
// TLS needs TLS, token-protected streams need a token).
absl::Status CheckServerSecurity(const v1::ServerConfig& server);

// Turn a --lidar URI into the typed options of `source.lidar` and a
// --motors URI or word into those of `motors.driver` (the daemon passes the
// registries' ParseUri).
struct DeviceUriParsers {
  std::function<absl::Status(const std::string& uri, v1::SourceConfig* source)> source;
  std::function<absl::Status(const std::string& uri, v1::MotorsConfig* motors)> motors;
};

// Every rule a complete (defaults materialised) config must keep: the
// schema's (rules), the server's security, the sensors', the recording's.
// The start-up check and Daemon.UpdateConfig's; the error names the field.
absl::Status CheckDaemonConfig(const v1::DaemonConfig& config);

// The effective daemon config: the file (or nothing), then the overrides,
// then, with `parsers`, source.lidar_uri turned into source.lidar and
// motors.uri into motors.driver (a flag wins over the typed form in the
// file; the file may give one of them, not both; the URI is cleared once
// parsed), then every default made
// explicit, then validated against the schema rules. Every error is
// INVALID_ARGUMENT or NOT_FOUND and names the field or file.
absl::StatusOr<v1::DaemonConfig> BuildDaemonConfig(const std::optional<std::string>& path,
                                                   const DaemonConfigOverrides& overrides,
                                                   const DeviceUriParsers& parsers = {});

}  // namespace legd::config
