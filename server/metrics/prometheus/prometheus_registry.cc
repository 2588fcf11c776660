#include "server/metrics/prometheus/prometheus_registry.h"

#include <deque>
#include <functional>
#include <map>
#include <mutex>

#include "prometheus/counter.h"
#include "prometheus/family.h"
#include "prometheus/gauge.h"
#include "prometheus/histogram.h"

namespace legd::metrics {
namespace {

class CounterAdapter final : public Counter {
 public:
  explicit CounterAdapter(prometheus::Counter* c) : c_(c) {}
  void Increment(double by) override { c_->Increment(by); }

 private:
  prometheus::Counter* c_;
};

class GaugeAdapter final : public Gauge {
 public:
  explicit GaugeAdapter(prometheus::Gauge* g) : g_(g) {}
  void Set(double value) override { g_->Set(value); }

 private:
  prometheus::Gauge* g_;
};

class HistogramAdapter final : public Histogram {
 public:
  explicit HistogramAdapter(prometheus::Histogram* h) : h_(h) {}
  void Observe(double value) override { h_->Observe(value); }

 private:
  prometheus::Histogram* h_;
};

// One adapter per distinct label set; prometheus-cpp returns the same child
// for the same labels, and so do we.
template <typename Metric, typename Adapter, typename PromMetric>
class FamilyAdapter final : public Family<Metric> {
 public:
  using Maker = std::function<PromMetric*(const Labels&)>;
  explicit FamilyAdapter(Maker make) : make_(std::move(make)) {}
  Metric* Add(const Labels& labels) override {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = children_.find(labels);
    if (it == children_.end()) {
      it = children_.emplace(labels, std::make_unique<Adapter>(make_(labels))).first;
    }
    return it->second.get();
  }

 private:
  Maker make_;
  std::mutex mu_;
  std::map<Labels, std::unique_ptr<Adapter>> children_;
};

using CounterFamily = FamilyAdapter<Counter, CounterAdapter, prometheus::Counter>;
using GaugeFamily = FamilyAdapter<Gauge, GaugeAdapter, prometheus::Gauge>;
using HistogramFamily = FamilyAdapter<Histogram, HistogramAdapter, prometheus::Histogram>;

}  // namespace

class PrometheusRegistry::Families {
 public:
  std::mutex mu;
  std::deque<std::unique_ptr<CounterFamily>> counters;
  std::deque<std::unique_ptr<GaugeFamily>> gauges;
  std::deque<std::unique_ptr<HistogramFamily>> histograms;
};

PrometheusRegistry::PrometheusRegistry()
    : registry_(std::make_shared<prometheus::Registry>()),
      families_(std::make_unique<Families>()) {}

PrometheusRegistry::~PrometheusRegistry() = default;

Family<Counter>* PrometheusRegistry::NewCounterFamily(const std::string& name,
                                                      const std::string& help) {
  auto& family = prometheus::BuildCounter().Name(name).Help(help).Register(*registry_);
  std::lock_guard<std::mutex> lock(families_->mu);
  families_->counters.push_back(
      std::make_unique<CounterFamily>([&family](const Labels& l) { return &family.Add(l); }));
  return families_->counters.back().get();
}

Family<Gauge>* PrometheusRegistry::NewGaugeFamily(const std::string& name,
                                                  const std::string& help) {
  auto& family = prometheus::BuildGauge().Name(name).Help(help).Register(*registry_);
  std::lock_guard<std::mutex> lock(families_->mu);
  families_->gauges.push_back(
      std::make_unique<GaugeFamily>([&family](const Labels& l) { return &family.Add(l); }));
  return families_->gauges.back().get();
}

Family<Histogram>* PrometheusRegistry::NewHistogramFamily(
    const std::string& name, const std::string& help, const std::vector<double>& bucket_bounds) {
  auto& family = prometheus::BuildHistogram().Name(name).Help(help).Register(*registry_);
  std::lock_guard<std::mutex> lock(families_->mu);
  families_->histograms.push_back(std::make_unique<HistogramFamily>(
      [&family, bucket_bounds](const Labels& l) { return &family.Add(l, bucket_bounds); }));
  return families_->histograms.back().get();
}

}  // namespace legd::metrics
