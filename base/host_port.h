#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace legd {

struct HostPort {
  std::string host;  // IPv4/IPv6 literal or name; brackets stripped for IPv6
  uint16_t port = 0;
};

// Parses "host:port" or "[v6]:port". The host must be non-empty and the port a
// decimal number in 0..65535 (0 asks the OS for a free port).
absl::StatusOr<HostPort> ParseHostPort(absl::string_view text);

// A host with or without ":port", as an HTTP Host header carries it (RFC 9110
// section 7.2): "name", "name:port", "1.2.3.4:port", "[v6]" or "[v6]:port".
struct HostMaybePort {
  std::string host;  // brackets stripped for IPv6
  std::optional<uint16_t> port;
};

// Parses that form. Stricter than ParseHostPort about the host, since it
// reads what peers send: a name is letters, digits, '-', '.' and '_'; an
// IPv6 literal in brackets is hex digits, ':' and '.'.
absl::StatusOr<HostMaybePort> ParseHostMaybePort(absl::string_view text);

// Formats a host and port back into "host:port" ("[v6]:port" for IPv6).
std::string FormatHostPort(absl::string_view host, int port);

}  // namespace legd
