#include "server/web/plaintext_guard.h"

namespace legd::web {

absl::Status CheckPlaintextExposure(bool tls_configured, rpc::Access access, absl::string_view peer,
                                    bool carries_token) {
  // Stopping is never refused.
  if (!tls_configured || access == rpc::Access::kStop || rpc::IsLoopbackPeer(peer))
    return absl::OkStatus();
  if (carries_token) {
    return absl::PermissionDeniedError(
        "TLS is configured: the plain-HTTP live view takes the token from loopback only (open it "
        "through "
        "an SSH tunnel, or use the TLS gRPC API)");
  }
  if (access == rpc::Access::kControl) {
    return absl::PermissionDeniedError(
        "TLS is configured: the plain-HTTP live view takes controls from loopback only (open it "
        "through "
        "an SSH tunnel, or use the TLS gRPC API)");
  }
  return absl::OkStatus();
}

}  // namespace legd::web
