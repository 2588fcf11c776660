#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "base/host_port.h"

namespace legd::web {

// The names the live view answers to (docs/live-view.md, Security).
//
// DNS rebinding lets a page on any web site reach a listener on loopback:
// evil.example is served first from the attacker's server, then resolves
// to 127.0.0.1, and the browser takes legd for that site - Origin equals
// Host and the peer is loopback, so nothing else tells the two apart. The
// Host header does: it carries the name the browser used, so a request
// addressed to a name that is not legd's is refused before anything else.
//
// Always allowed, on any port: `localhost` and IP literals. An IP literal
// cannot be rebound (it never goes through DNS), and any port keeps SSH
// tunnels (`ssh -L 9000:127.0.0.1:8080`) working; webpack-dev-server and
// Vite allow the same by default for the same reasons. Names beyond
// localhost are allowed only when listed.
class HostAllowList {
 public:
  HostAllowList() = default;  // localhost and IP literals only

  // `entries`: "name" (any port) or "name:port" (ParseHostMaybePort);
  // INVALID_ARGUMENT names the first entry that is neither.
  static absl::StatusOr<HostAllowList> Create(const std::vector<std::string>& entries);
  // `entries` and the listener's own address: its host on its port or, for
  // port 0, on any port. That covers the bound address, known only once
  // the server listens, without changing the list while requests may be
  // read from it.
  static absl::StatusOr<HostAllowList> ForListener(std::vector<std::string> entries,
                                                   const HostPort& address);

  // `host_header`: the request's Host header; nullptr when it has none,
  // which is refused (HTTP/1.1 requires it, and browsers always send it).
  bool Allows(const char* host_header) const;

 private:
  struct Entry {
    std::string host;  // lower case
    std::optional<uint16_t> port;
  };
  std::vector<Entry> entries_;
};

}  // namespace legd::web
