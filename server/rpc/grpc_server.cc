#include "server/rpc/grpc_server.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"

namespace legd::rpc {
namespace {

int Millis(double seconds) { return static_cast<int>(seconds * 1000.0); }

// Frames are at most a scan of a few thousand beams; 16 MiB leaves room for
// the densest R2000 setting (25200 beams) many times over.
constexpr int kMaxSendBytes = 16 << 20;

absl::StatusOr<std::string> ReadPem(const std::string& field, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(
        absl::StrCat(field, ": cannot read '", path, "': ", std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN ") == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": '", path, "' is not a PEM file"));
  }
  return text.str();
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ServerCredentialsFor(
    const v1::ServerConfig& config) {
  if (config.tls_cert_file().empty()) return grpc::InsecureServerCredentials();
  ASSIGN_OR_RETURN(auto cert, ReadPem("server.tls_cert_file", config.tls_cert_file()));
  ASSIGN_OR_RETURN(auto key, ReadPem("server.tls_key_file", config.tls_key_file()));
  grpc::SslServerCredentialsOptions options(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  options.pem_key_cert_pairs.push_back({key, cert});
  if (!config.tls_client_ca_file().empty()) {
    ASSIGN_OR_RETURN(auto ca, ReadPem("server.tls_client_ca_file", config.tls_client_ca_file()));
    options.pem_root_certs = ca;
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

absl::StatusOr<std::unique_ptr<GrpcServer>> GrpcServer::Start(
    const v1::ServerConfig& config, const std::vector<NamedService>& services) {
  ASSIGN_OR_RETURN(auto host_port, ParseHostPort(config.grpc_address()));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  ASSIGN_OR_RETURN(auto credentials, ServerCredentialsFor(config));

  std::unique_ptr<GrpcServer> self(new GrpcServer());
  grpc::ServerBuilder builder;
  // With TLS configured this is the only port: control never goes in plaintext.
  builder.AddListeningPort(config.grpc_address(), credentials, &self->port_);
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.max_request_bytes()));
  builder.SetMaxSendMessageSize(kMaxSendBytes);
  // A second daemon on the same port must fail, not split the traffic.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // Keepalive: detect dead Wi-Fi clients and keep NAT/AP mappings alive, and
  // let well-behaved clients ping while idle without being disconnected.
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, Millis(config.keepalive_time_s()));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, Millis(config.keepalive_timeout_s()));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                             Millis(config.keepalive_min_client_interval_s()));
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  for (const auto& s : services) {
    builder.RegisterService(s.service);
    self->service_names_.push_back(s.name);
  }

  self->server_ = builder.BuildAndStart();
  if (self->server_ == nullptr || self->port_ == 0) {
    return absl::UnavailableError(absl::StrCat(
        "cannot listen for gRPC on ", config.grpc_address(),
        ": address already in use (another legd running?) or not available on this host"));
  }
  self->listen_address_ = FormatHostPort(host_port.host, self->port_);
  self->SetServing(false);
  return self;
}

GrpcServer::~GrpcServer() { Shutdown(absl::ZeroDuration()); }

void GrpcServer::SetServing(bool serving) {
  legd::MutexLock l(&health_mu_);
  serving_ = serving;
  ApplyHealthLocked();
}

void GrpcServer::SetServiceUp(const std::string& name, bool up) {
  legd::MutexLock l(&health_mu_);
  service_up_[name] = up;
  ApplyHealthLocked();
}

void GrpcServer::ApplyHealthLocked() {
  auto* health = server_->GetHealthCheckService();
  if (health == nullptr) return;
  health->SetServingStatus(serving_);
  for (const auto& name : service_names_) {
    const auto it = service_up_.find(name);
    health->SetServingStatus(name, serving_ && (it == service_up_.end() || it->second));
  }
}

void GrpcServer::Shutdown(absl::Duration deadline) {
  if (shut_down_ || server_ == nullptr) return;
  shut_down_ = true;
  SetServing(false);
  // Shutdown() without a deadline waits forever on an endless stream.
  server_->Shutdown(absl::ToChronoTime(absl::Now() + deadline));
  server_->Wait();
}

}  // namespace legd::rpc
