#include "server/metrics/prometheus/metrics_http_server.h"

#include <exception>

#include "absl/strings/str_cat.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "drivers/net/socket.h"
#include "prometheus/exposer.h"

namespace legd::metrics {

absl::StatusOr<std::unique_ptr<MetricsHttpServer>> MetricsHttpServer::Start(
    const std::string& address, const PrometheusRegistry& registry) {
  ASSIGN_OR_RETURN(auto host_port, ParseHostPort(address));
  std::unique_ptr<prometheus::Exposer> exposer;
  try {
    // civetweb wants IPv6 literals in brackets, which FormatHostPort keeps.
    exposer = std::make_unique<prometheus::Exposer>(FormatHostPort(host_port.host, host_port.port),
                                                    /*num_threads=*/2);
  } catch (const std::exception& e) {
    return absl::UnavailableError(absl::StrCat("cannot serve metrics on ", address,
                                               " (address in use or not local?): ", e.what()));
  }
  exposer->RegisterCollectable(registry.collectable());
  const auto ports = exposer->GetListeningPorts();
  if (ports.empty() || ports.front() <= 0) {
    return absl::UnavailableError(absl::StrCat("metrics server on ", address, " bound no port"));
  }
  return std::unique_ptr<MetricsHttpServer>(
      new MetricsHttpServer(std::move(exposer), FormatHostPort(host_port.host, ports.front())));
}

MetricsHttpServer::MetricsHttpServer(std::unique_ptr<prometheus::Exposer> exposer,
                                     std::string listen_address)
    : exposer_(std::move(exposer)), listen_address_(std::move(listen_address)) {}

MetricsHttpServer::~MetricsHttpServer() {
  auto hp = ParseHostPort(listen_address_);
  if (!hp.ok()) return;
  // A wildcard listener is reached on loopback.
  const std::string host = hp->host == "0.0.0.0" || hp->host.empty() ? "127.0.0.1" : hp->host;
  if (host.find(':') != std::string::npos) return;  // IPv6: let civetweb take its time
  net::StopWakingListener(host, hp->port, [this] { exposer_.reset(); });
}

}  // namespace legd::metrics
