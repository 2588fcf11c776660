#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/host_port.h"

namespace legd {

// "scheme://path?key=value&key=value": the form of every --lidar URI.
struct SourceUri {
  std::string scheme;  // "bag", "capture", "r2000", ...
  std::string path;    // everything between :// and ?
  std::map<std::string, std::string> params;
};

// Parses the form only; each source checks its own path, keys and values.
// `default_scheme` applies to a bare path without "://".
absl::StatusOr<SourceUri> ParseSourceUri(const std::string& uri,
                                         const std::string& default_scheme = "");

// Checks that `uri` uses no keys outside `allowed`, naming the first stray one.
absl::Status CheckUriKeys(const SourceUri& uri, std::initializer_list<const char*> allowed);

// Reads a positive number parameter, or `fallback` when absent.
absl::StatusOr<double> PositiveParam(const SourceUri& uri, const std::string& key, double fallback);
// Reads an integer / a number in lo..hi, or `fallback` when absent;
// INVALID_ARGUMENT "key=value must be an integer in lo..hi" otherwise.
absl::StatusOr<int64_t> IntParam(const SourceUri& uri, const std::string& key, int64_t fallback,
                                 int64_t lo, int64_t hi);
absl::StatusOr<double> NumberParam(const SourceUri& uri, const std::string& key, double fallback,
                                   double lo, double hi);
// The device address of a network sensor's URI, "HOST[:PORT]" in its
// path: `default_port` when none is given (0: none given, the caller
// chooses). INVALID_ARGUMENT for an empty host, port 0 or a malformed path.
absl::StatusOr<HostPort> DeviceAddress(const SourceUri& uri, uint16_t default_port);
// A duration parameter given in milliseconds ("data_timeout_ms=400"), in lo..hi ms.
absl::StatusOr<absl::Duration> MillisecondsParam(const SourceUri& uri, const std::string& key,
                                                 absl::Duration fallback, int64_t lo_ms,
                                                 int64_t hi_ms);
// Reads "true"/"false", or `fallback` when absent.
absl::StatusOr<bool> BoolParam(const SourceUri& uri, const std::string& key, bool fallback);

}  // namespace legd
