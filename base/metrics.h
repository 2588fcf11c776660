#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace legd::metrics {

// The project's own small metrics interface. The core and the edges record
// through it; only server/metrics/prometheus/ knows about prometheus-cpp, and
// the null registry lets any component run (and be tested) with no exporter.
// Names follow Prometheus conventions: legd_ prefix, base units, _seconds and
// _total suffixes, few and bounded label values.

using Labels = std::map<std::string, std::string>;

// Buckets of legd_stage_latency_seconds: 10 us to 100 ms, the range between a
// fast stage on a small scan and a scan period, finest where the stages of a
// 3 600-beam scan lie (tens to hundreds of microseconds), with a bound at
// the periods of 40, 20 and 10 Hz scans.
inline const std::vector<double> kStageLatencyBuckets = {1e-5, 2.5e-5, 5e-5,   7.5e-5, 1e-4, 1.5e-4,
                                                         2e-4, 3e-4,   5e-4,   7.5e-4, 1e-3, 2.5e-3,
                                                         5e-3, 1e-2,   2.5e-2, 5e-2,   1e-1};
// Buckets of end-to-end latencies (scan to subscribers): 100 us to 1 s,
// finest below 5 ms, where a daemon keeping up with its LiDAR is, and with
// a bound at one and one and a half scan periods of the usual rates (50,
// 40, 25, 20, 10 Hz: 20, 25, 40, 50, 100 ms; 30, 75, 150 ms), so that
// "p99 above a scan period" is read off a bucket, not interpolated.
inline const std::vector<double> kEndToEndLatencyBuckets = {
    1e-4, 2e-4,   3e-4, 5e-4,   7.5e-4, 1e-3,   1.25e-3, 1.5e-3, 2e-3, 2.5e-3,
    3e-3, 4e-3,   5e-3, 7.5e-3, 1e-2,   1.5e-2, 2e-2,    2.5e-2, 3e-2, 4e-2,
    5e-2, 7.5e-2, 0.1,  0.15,   0.2,    0.25,   0.5,     1};

class Counter {
 public:
  virtual ~Counter() = default;
  virtual void Increment(double by = 1.0) = 0;
};

class Gauge {
 public:
  virtual ~Gauge() = default;
  virtual void Set(double value) = 0;
};

class Histogram {
 public:
  virtual ~Histogram() = default;
  virtual void Observe(double value) = 0;
};

// A metric name with a fixed set of label keys; Add() returns the child for
// one set of label values. Returned pointers live as long as the registry.
template <typename Metric>
class Family {
 public:
  virtual ~Family() = default;
  virtual Metric* Add(const Labels& labels) = 0;
};

class Registry {
 public:
  virtual ~Registry() = default;
  virtual Family<Counter>* NewCounterFamily(const std::string& name, const std::string& help) = 0;
  virtual Family<Gauge>* NewGaugeFamily(const std::string& name, const std::string& help) = 0;
  virtual Family<Histogram>* NewHistogramFamily(const std::string& name, const std::string& help,
                                                const std::vector<double>& bucket_bounds) = 0;
};

// A registry whose metrics record nothing.
std::unique_ptr<Registry> CreateNullRegistry();

}  // namespace legd::metrics
