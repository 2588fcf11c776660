#include "client/daemon_client.h"

#include "absl/strings/str_cat.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"

namespace legd::client {

absl::Status FromGrpcStatus(const grpc::Status& status, const std::string& what) {
  if (status.ok()) return absl::OkStatus();
  std::string message = status.error_message();
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE ||
      status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    message = absl::StrCat("daemon unreachable (", message, ")");
  }
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                      absl::StrCat(what, ": ", message));
}

DaemonClient::DaemonClient(const std::string& address, absl::Duration timeout)
    : address_(address),
      timeout_(timeout),
      channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())) {}

absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> DaemonClient::CheckHealth(
    const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(channel_);
  grpc::ClientContext ctx;
  ctx.set_deadline(absl::ToChronoTime(absl::Now() + timeout_));
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  const grpc::Status s = stub->Check(&ctx, req, &resp);
  if (!s.ok()) return FromGrpcStatus(s, absl::StrCat("health check of ", address_));
  return resp.status();
}

absl::StatusOr<v1::GetStatusResponse> DaemonClient::GetStatus() {
  auto stub = v1::Daemon::NewStub(channel_);
  grpc::ClientContext ctx;
  ctx.set_deadline(absl::ToChronoTime(absl::Now() + timeout_));
  v1::GetStatusResponse resp;
  const grpc::Status s = stub->GetStatus(&ctx, v1::GetStatusRequest(), &resp);
  if (!s.ok()) return FromGrpcStatus(s, absl::StrCat("GetStatus on ", address_));
  return resp;
}

}  // namespace legd::client
