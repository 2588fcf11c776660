#pragma once

#include <cstdint>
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

// Formats a host and port back into "host:port" ("[v6]:port" for IPv6).
std::string FormatHostPort(absl::string_view host, int port);

}  // namespace legd
