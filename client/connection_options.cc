#include "client/connection_options.h"

#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"

namespace legd::client {
namespace {

absl::StatusOr<std::string> ReadFile(const std::string& option, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("--", option, ": cannot read '", path, "'"));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every legd RPC may be retried: the control calls set a state (locking,
// following on/off, e-stop), so repeating one is harmless. Only UNAVAILABLE,
// and a stream only until its first reply, as gRPC retries do.
constexpr char kRetryUnavailable[] = R"json({
  "methodConfig": [{
    "name": [{"service": "legd.v1.Daemon"}, {"service": "legd.v1.Perception"},
             {"service": "legd.v1.Following"}, {"service": "grpc.health.v1.Health"}],
    "retryPolicy": {
      "maxAttempts": 5,
      "initialBackoff": "0.1s",
      "maxBackoff": "1s",
      "backoffMultiplier": 2,
      "retryableStatusCodes": ["UNAVAILABLE"]
    }
  }]
})json";

}  // namespace

absl::StatusOr<Connection> Connect(const ConnectionOptions& o) {
  Connection c;
  if (!o.token_file.empty()) {
    ASSIGN_OR_RETURN(auto text, ReadFile("token_file", o.token_file));
    c.token = std::string(absl::StripAsciiWhitespace(text.substr(0, text.find('\n'))));
    if (c.token.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--token_file: '", o.token_file, "' holds no token"));
    }
  }
  if (o.tls_cert_file.empty() != o.tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls_cert_file and --tls_key_file go together");
  }
  if (!o.tls_cert_file.empty() && o.tls_ca_file.empty()) {
    return absl::InvalidArgumentError("a client certificate needs --tls_ca_file (TLS) too");
  }
  grpc::ChannelArguments args;
  // Each client its own connection: gRPC would otherwise share one TCP
  // connection among all channels to the same address in the process, and
  // the daemon limits streams per connection.
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  // Streams of scans are large; the daemon caps them at 16 MiB.
  args.SetMaxReceiveMessageSize(16 << 20);
  // A call or stream that finds no connection is retried for ~1.5 s instead
  // of failing at once: gRPC 1.51 can report a connect that is merely in
  // progress as failed (it reads errno after calls that may change it;
  // grpc/grpc#35064), and a subscriber that starts while legd restarts
  // should get its stream. Reconnects stay 0.1-1 s apart: the daemon is
  // on the robot or its LAN, so a retry is cheap and a late one is not.
  args.SetInt(GRPC_ARG_ENABLE_RETRIES, 1);
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  args.SetServiceConfigJSON(kRetryUnavailable);
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (o.tls_ca_file.empty()) {
    creds = grpc::InsecureChannelCredentials();
  } else {
    grpc::SslCredentialsOptions ssl;
    ASSIGN_OR_RETURN(auto ca, ReadFile("tls_ca_file", o.tls_ca_file));
    ssl.pem_root_certs = ca;
    if (!o.tls_cert_file.empty()) {
      ASSIGN_OR_RETURN(auto cert, ReadFile("tls_cert_file", o.tls_cert_file));
      ASSIGN_OR_RETURN(auto key, ReadFile("tls_key_file", o.tls_key_file));
      ssl.pem_cert_chain = cert;
      ssl.pem_private_key = key;
    }
    creds = grpc::SslCredentials(ssl);
    if (!o.tls_server_name.empty()) args.SetSslTargetNameOverride(o.tls_server_name);
  }
  c.channel = grpc::CreateCustomChannel(o.address, creds, args);
  return c;
}

}  // namespace legd::client
