#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/mutex.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server.h"
#include "legd/v1/config.pb.h"

namespace legd::rpc {

// The daemon's gRPC server: health checking (overall and per service),
// reflection, keepalive for clients on flaky links, and an exclusive port.
// Plaintext, or TLS from server.tls_cert_file/tls_key_file, with client
// certificates required and verified against tls_client_ca_file when set.
// NOT_FOUND / INVALID_ARGUMENT naming the field for unreadable or non-PEM files.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentialsFor(
    const v1::ServerConfig& config);

class GrpcServer {
 public:
  // A service and its full proto name ("legd.v1.Daemon"), the name health
  // checks use for it.
  struct NamedService {
    std::string name;
    grpc::Service* service;
  };

  // Binds config.grpc_address and starts serving `services` (not owned; they
  // must outlive the server). Health starts NOT_SERVING until SetServing(true).
  // A port already in use is UNAVAILABLE naming the address: gRPC 1.51 would
  // otherwise share it silently through SO_REUSEPORT, so that is turned off.
  static absl::StatusOr<std::unique_ptr<GrpcServer>> Start(
      const v1::ServerConfig& config, const std::vector<NamedService>& services);
  ~GrpcServer();

  // The bound address with the real port (differs from the config for port 0).
  const std::string& listen_address() const { return listen_address_; }
  int port() const { return port_; }

  // Sets health for "" (the whole server) and for every service it serves
  // that is not held down (SetServiceUp).
  void SetServing(bool serving);
  // Holds one service ("legd.v1.Perception") NOT_SERVING while `up` is
  // false, whatever the server's own health; SERVING again with the server.
  // Services start up.
  void SetServiceUp(const std::string& name, bool up);

  // Stops accepting calls and waits up to `deadline` for open ones; streams
  // still open then are cancelled (clients see UNAVAILABLE/CANCELLED).
  void Shutdown(absl::Duration deadline);

 private:
  GrpcServer() = default;
  void ApplyHealthLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(health_mu_);

  std::unique_ptr<grpc::Server> server_;
  std::vector<std::string> service_names_;
  legd::Mutex health_mu_;
  bool serving_ ABSL_GUARDED_BY(health_mu_) = false;
  std::map<std::string, bool> service_up_ ABSL_GUARDED_BY(health_mu_);
  std::string listen_address_;
  int port_ = 0;
  bool shut_down_ = false;
};

}  // namespace legd::rpc
