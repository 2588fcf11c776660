#pragma once

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "server/rpc/auth_policy.h"

namespace legd::web {

// The live view is plain HTTP. When the API is served over TLS the operator
// has said the network is not to be trusted, so this listener then takes
// nothing secret or steering from the network: controls (lock, release,
// follow) and anything carrying the token are accepted from loopback peers
// only - a local browser or an SSH tunnel - and refused for the others with
// the way out. An emergency stop needs no secret and stays open to anyone
// the auth policy lets stop the robot.
//
// `tls_configured`: server.tls_cert_file is set; `peer` as gRPC names it;
// `carries_token`: the request presents a bearer token.
absl::Status CheckPlaintextExposure(bool tls_configured, rpc::Access access, absl::string_view peer,
                                    bool carries_token);

}  // namespace legd::web
