#pragma once

#include <memory>

#include "base/metrics.h"
#include "prometheus/registry.h"

namespace legd::metrics {

// The metrics interface backed by a prometheus-cpp registry. The underlying
// registry is exposed for the HTTP exposer only.
class PrometheusRegistry final : public Registry {
 public:
  PrometheusRegistry();
  ~PrometheusRegistry() override;

  Family<Counter>* NewCounterFamily(const std::string& name, const std::string& help) override;
  Family<Gauge>* NewGaugeFamily(const std::string& name, const std::string& help) override;
  Family<Histogram>* NewHistogramFamily(const std::string& name, const std::string& help,
                                        const std::vector<double>& bucket_bounds) override;

  std::shared_ptr<prometheus::Registry> collectable() const { return registry_; }

 private:
  class Families;
  std::shared_ptr<prometheus::Registry> registry_;
  std::unique_ptr<Families> families_;
};

}  // namespace legd::metrics
