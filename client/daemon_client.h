#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "legd/v1/daemon.grpc.pb.h"

namespace legd::client {

// A small blocking client for the daemon's health and status RPCs, used by
// legctl and the tests. Every call has a deadline; failures are absl::Status
// values with a one-line message naming the address, never a crash.
class DaemonClient {
 public:
  DaemonClient(const std::string& address, absl::Duration timeout);

  // grpc.health.v1 Check for `service` ("" = the whole daemon).
  absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> CheckHealth(
      const std::string& service = "");

  absl::StatusOr<v1::GetStatusResponse> GetStatus();

  const std::string& address() const { return address_; }

 private:
  std::string address_;
  absl::Duration timeout_;
  std::shared_ptr<grpc::Channel> channel_;
};

// Maps a gRPC status onto absl (the codes are numerically equal), adding the
// RPC and address so the message stands on its own.
absl::Status FromGrpcStatus(const grpc::Status& status, const std::string& what);

}  // namespace legd::client
