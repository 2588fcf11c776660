#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/metrics/prometheus/prometheus_registry.h"

namespace prometheus {
class Exposer;
}

namespace legd::metrics {

// Serves a registry at http://ADDRESS/metrics (prometheus-cpp pull, civetweb).
class MetricsHttpServer {
 public:
  // Binds `address` ("host:port"; port 0 picks a free one). Fails with
  // UNAVAILABLE naming the address when it cannot be bound.
  static absl::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(
      const std::string& address, const PrometheusRegistry& registry);
  ~MetricsHttpServer();

  // The address actually bound, with the real port.
  const std::string& listen_address() const { return listen_address_; }

 private:
  MetricsHttpServer(std::unique_ptr<prometheus::Exposer> exposer, std::string listen_address);
  std::unique_ptr<prometheus::Exposer> exposer_;
  std::string listen_address_;
};

}  // namespace legd::metrics
