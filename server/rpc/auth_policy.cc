#include "server/rpc/auth_policy.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "proto/status_details.h"

namespace legd::rpc {
namespace {

constexpr size_t kMinTokenLength = 16;

}  // namespace

bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  // Every byte of the longer string is visited whatever the contents, so
  // the time leaks the length at most.
  const size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  // volatile: keep the compiler from turning the loop into an early exit.
  volatile unsigned char result = diff;
  return result == 0;
}

bool IsLoopbackPeer(absl::string_view peer) {
  if (absl::StartsWith(peer, "unix:")) return true;
  if (absl::ConsumePrefix(&peer, "ipv4:")) return absl::StartsWith(peer, "127.");
  if (absl::ConsumePrefix(&peer, "ipv6:")) {
    return absl::StartsWith(peer, "[::1]:") || absl::StartsWith(peer, "[::ffff:127.");
  }
  return false;
}

absl::StatusOr<AuthPolicy> AuthPolicy::FromConfig(const v1::ServerConfig& server) {
  const std::string& path = server.auth_token_file();
  if (path.empty()) return AuthPolicy();
  struct stat st;
  if (stat(path.c_str(), &st) != 0) {
    return absl::NotFoundError(
        absl::StrCat("server.auth_token_file '", path, "': ", std::strerror(errno)));
  }
  // Others must not read or write it, nor the group write it. A group may
  // read it: container platforms hand secrets to a service through its
  // group (Kubernetes fsGroup), as /etc/ssl/private does.
  if ((st.st_mode & 0026) != 0) {
    return absl::PermissionDeniedError(absl::StrFormat(
        "server.auth_token_file '%s' is open to others (mode %04o); run chmod 600 on it", path,
        st.st_mode & 07777));
  }
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    return absl::InvalidArgumentError(
        absl::StrCat("server.auth_token_file '", path, "': cannot read a token from it"));
  }
  const std::string token(absl::StripAsciiWhitespace(line));
  if (token.size() < kMinTokenLength) {
    return absl::InvalidArgumentError(
        absl::StrCat("server.auth_token_file '", path, "': the token must be at least ",
                     kMinTokenLength, " characters (e.g. openssl rand -hex 32)"));
  }
  return AuthPolicy(token, server.require_token_for_streams());
}

absl::Status AuthPolicy::Check(Access access, absl::string_view peer,
                               const std::optional<absl::string_view>& authorization) const {
  if (access == Access::kStop) return absl::OkStatus();
  const bool needs_token = access == Access::kControl || streams_need_token_;
  if (!token_) {
    if (access == Access::kControl && !IsLoopbackPeer(peer)) {
      return WithReason(
          absl::PermissionDeniedError(
              "control RPCs from other hosts need a token: start legd with --auth_token_file"),
          kReasonLoopbackOnly);
    }
    return absl::OkStatus();
  }
  if (!needs_token) return absl::OkStatus();
  if (!authorization) {
    return WithReason(
        absl::UnauthenticatedError("missing 'authorization: Bearer <token>' metadata"),
        kReasonTokenMissing);
  }
  absl::string_view value = *authorization;
  if (!absl::ConsumePrefix(&value, "Bearer ")) {
    return WithReason(absl::UnauthenticatedError("authorization metadata must be 'Bearer <token>'"),
                      kReasonTokenInvalid);
  }
  if (!ConstantTimeEquals(value, *token_)) {
    return WithReason(absl::UnauthenticatedError("invalid token"), kReasonTokenInvalid);
  }
  return absl::OkStatus();
}

}  // namespace legd::rpc
