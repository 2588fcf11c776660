#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "legd/v1/config.pb.h"

namespace legd::rpc {

// What an RPC does, for authorization.
enum class Access {
  kRead,     // streams and status
  kControl,  // LockTarget, ReleaseTarget, SetFollowing, ClearEmergencyStop, ReloadModel,
             // PublishScans
  kStop,     // EmergencyStop: always allowed, stopping is safe
};

// Who may call what (docs/api.md, Security). With a bearer token
// configured, control RPCs need `authorization: Bearer <token>` from every
// peer, loopback included; without one, they are accepted from loopback
// peers only. Streams and status need the token only when configured so.
// The token is compared in constant time and never logged or echoed.
class AuthPolicy {
 public:
  // No token: control from loopback only.
  AuthPolicy() = default;
  AuthPolicy(std::string token, bool streams_need_token)
      : token_(std::move(token)), streams_need_token_(streams_need_token) {}

  // From server.auth_token_file: the first line, at least 16 characters, in
  // a file others can neither read nor write and its group cannot write
  // (PERMISSION_DENIED otherwise, naming the file and the fix).
  static absl::StatusOr<AuthPolicy> FromConfig(const v1::ServerConfig& server);

  // `authorization`: the request's authorization metadata, if any.
  // UNAUTHENTICATED: token needed but missing, malformed or wrong;
  // PERMISSION_DENIED: a control RPC from a remote peer with no token set up.
  absl::Status Check(Access access, absl::string_view peer,
                     const std::optional<absl::string_view>& authorization) const;

  bool has_token() const { return token_.has_value(); }

 private:
  std::optional<std::string> token_;
  bool streams_need_token_ = false;
};

// gRPC peer strings: "ipv4:127.0.0.1:5000", "ipv6:[::1]:5000",
// "ipv6:[::ffff:127.0.0.1]:5000" and "unix:..." are local.
bool IsLoopbackPeer(absl::string_view peer);

// Equal strings, in time that depends only on their lengths.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b);

}  // namespace legd::rpc
