#pragma once

#include "absl/status/status.h"
#include "grpcpp/support/status.h"

namespace legd {

// absl and gRPC share their status codes numerically; the error details an
// absl::Status carries as payloads (proto/status_details.h) go into the
// google.rpc.Status of gRPC's `grpc-status-details-bin` trailer.
grpc::Status ToGrpcStatus(const absl::Status& s);
// The other way (clients): the code, the message and the details as
// payloads again. A trailer that does not parse is ignored.
absl::Status FromGrpcStatus(const grpc::Status& s);

}  // namespace legd
