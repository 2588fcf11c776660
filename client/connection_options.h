#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/channel.h"

namespace legd::client {

// How to reach legd: address, TLS files, token. Plaintext when no TLS file
// is given.
struct ConnectionOptions {
  std::string address = "127.0.0.1:50051";
  // The CA that signed legd's certificate; enables TLS.
  std::string tls_ca_file;
  // A client certificate and key, for daemons that require mutual TLS.
  std::string tls_cert_file;
  std::string tls_key_file;
  // The name to check the server certificate against, when it differs from
  // the host in `address` (e.g. a certificate for "legd" reached by IP).
  std::string tls_server_name;
  // A file whose first line is the bearer token for control RPCs.
  std::string token_file;
  // Deadline of each unary call (streams have none).
  absl::Duration timeout = absl::Seconds(3);
};

// A channel for `options`, with the token read. INVALID_ARGUMENT or
// NOT_FOUND naming the option when a file is unreadable or inconsistent.
struct Connection {
  std::shared_ptr<grpc::Channel> channel;
  std::string token;  // empty: none
};
absl::StatusOr<Connection> Connect(const ConnectionOptions& options);

}  // namespace legd::client
