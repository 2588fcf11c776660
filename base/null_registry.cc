#include "base/metrics.h"

namespace legd::metrics {
namespace {

class NullCounter final : public Counter {
 public:
  void Increment(double) override {}
};
class NullGauge final : public Gauge {
 public:
  void Set(double) override {}
};
class NullHistogram final : public Histogram {
 public:
  void Observe(double) override {}
};

template <typename Metric, typename Null>
class NullFamily final : public Family<Metric> {
 public:
  Metric* Add(const Labels&) override { return &metric_; }

 private:
  Null metric_;
};

class NullRegistry final : public Registry {
 public:
  Family<Counter>* NewCounterFamily(const std::string&, const std::string&) override {
    return &counters_;
  }
  Family<Gauge>* NewGaugeFamily(const std::string&, const std::string&) override {
    return &gauges_;
  }
  Family<Histogram>* NewHistogramFamily(const std::string&, const std::string&,
                                        const std::vector<double>&) override {
    return &histograms_;
  }

 private:
  NullFamily<Counter, NullCounter> counters_;
  NullFamily<Gauge, NullGauge> gauges_;
  NullFamily<Histogram, NullHistogram> histograms_;
};

}  // namespace

std::unique_ptr<Registry> CreateNullRegistry() { return std::make_unique<NullRegistry>(); }

}  // namespace legd::metrics
