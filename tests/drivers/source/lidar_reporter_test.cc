// What every live LiDAR source reports: the driver's phase as the source
// component's state, its counters exported as increments (never twice),
// reconnects counted from the second session on.

#include "drivers/source/lidar_reporter.h"

#include <map>
#include <memory>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::source {
namespace {

using ::testing::HasSubstr;

// Records every metric's value by name.
class RecordingRegistry final : public metrics::Registry {
 public:
  std::map<std::string, double> values;

  metrics::Family<metrics::Counter>* NewCounterFamily(const std::string& name,
                                                      const std::string&) override {
    return Keep<metrics::Counter, CounterImpl>(name);
  }
  metrics::Family<metrics::Gauge>* NewGaugeFamily(const std::string& name,
                                                  const std::string&) override {
    return Keep<metrics::Gauge, GaugeImpl>(name);
  }
  metrics::Family<metrics::Histogram>* NewHistogramFamily(const std::string&, const std::string&,
                                                          const std::vector<double>&) override {
    return nullptr;
  }

 private:
  struct CounterImpl final : metrics::Counter {
    double* v;
    void Increment(double by) override { *v += by; }
  };
  struct GaugeImpl final : metrics::Gauge {
    double* v;
    void Set(double value) override { *v = value; }
  };
  template <typename Metric, typename Impl>
  struct FamilyImpl final : metrics::Family<Metric> {
    Impl metric;
    Metric* Add(const metrics::Labels&) override { return &metric; }
  };
  template <typename Metric, typename Impl>
  metrics::Family<Metric>* Keep(const std::string& name) {
    auto f = std::make_unique<FamilyImpl<Metric, Impl>>();
    f->metric.v = &values[name];
    auto* raw = f.get();
    owned_.push_back(std::shared_ptr<void>(
        f.release(), [](void* p) { delete static_cast<FamilyImpl<Metric, Impl>*>(p); }));
    return raw;
  }
  std::vector<std::shared_ptr<void>> owned_;
};

struct FakeState {
  enum class Phase { kStarting, kStreaming, kReconnecting, kStopped };
  Phase phase = Phase::kStarting;
  std::string device;
  double scan_rate_hz = 0;
  uint64_t scans = 0;
  uint64_t sessions = 0;
  uint64_t lost = 0;
  std::string last_error;
};

struct Reported {
  v1::ComponentState state = v1::COMPONENT_STATE_UNSPECIFIED;
  std::string detail;
};

TEST(LidarReporterTest, PhasesBecomeStatesAndCountersIncrementOnce) {
  RecordingRegistry m;
  Reported last;
  LidarReporter<FakeState> r(
      &m, "fake://10.0.0.9:7",
      {{"legd_lidar_lost_total", "lost", [](const FakeState& s) { return s.lost; }}},
      [&last](v1::ComponentState state, const std::string& detail) {
        last = {state, detail};
      });
  FakeState s;
  r.Report(s, "");
  EXPECT_EQ(last.state, v1::COMPONENT_STATE_STARTING);
  EXPECT_THAT(last.detail, HasSubstr("connecting to fake://10.0.0.9:7"));

  s.phase = FakeState::Phase::kStreaming;
  s.device = "Fake 3000";
  s.scan_rate_hz = 25;
  s.sessions = 1;
  s.scans = 10;
  s.lost = 2;
  r.Report(s, "2 lost");
  EXPECT_EQ(last.state, v1::COMPONENT_STATE_RUNNING);
  EXPECT_THAT(last.detail,
              HasSubstr("fake://10.0.0.9:7: Fake 3000 at 25.0 Hz, 10 scans, 0 reconnects, 2 lost"));
  EXPECT_EQ(m.values["legd_lidar_connected"], 1);
  EXPECT_EQ(m.values["legd_lidar_scan_rate_hertz"], 25);
  EXPECT_EQ(m.values["legd_lidar_lost_total"], 2);
  r.Report(s, "2 lost");  // the same state again adds nothing
  EXPECT_EQ(m.values["legd_lidar_lost_total"], 2);
  EXPECT_EQ(m.values["legd_lidar_reconnects_total"], 0);

  s.phase = FakeState::Phase::kReconnecting;
  s.last_error = "connection refused";
  r.Report(s, "2 lost");
  EXPECT_EQ(last.state, v1::COMPONENT_STATE_DEGRADED);
  EXPECT_THAT(last.detail, HasSubstr("reconnecting after: connection refused"));
  EXPECT_EQ(m.values["legd_lidar_connected"], 0);

  s.phase = FakeState::Phase::kStreaming;
  s.sessions = 3;  // two reconnects
  s.lost = 5;
  r.Report(s, "");
  EXPECT_EQ(m.values["legd_lidar_reconnects_total"], 2);
  EXPECT_EQ(m.values["legd_lidar_lost_total"], 5);

  s.phase = FakeState::Phase::kStopped;
  r.Report(s, "");
  EXPECT_EQ(last.state, v1::COMPONENT_STATE_STOPPED);
}

}  // namespace
}  // namespace legd::source
