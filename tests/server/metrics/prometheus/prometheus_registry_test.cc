#include "server/metrics/prometheus/prometheus_registry.h"

#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "prometheus/text_serializer.h"

namespace legd::metrics {
namespace {

using ::testing::HasSubstr;

std::string Expose(const PrometheusRegistry& r) {
  std::ostringstream out;
  prometheus::TextSerializer().Serialize(out, r.collectable()->Collect());
  return out.str();
}

TEST(PrometheusRegistryTest, CountersGaugesHistogramsAppearWithLabels) {
  PrometheusRegistry r;
  auto* scans = r.NewCounterFamily("legd_scans_total", "Scans");
  scans->Add({{"source", "sim"}})->Increment();
  scans->Add({{"source", "sim"}})->Increment(2);
  EXPECT_EQ(scans->Add({{"source", "sim"}}), scans->Add({{"source", "sim"}}));
  r.NewGaugeFamily("legd_tracks", "Tracks")->Add({})->Set(3);
  auto* h = r.NewHistogramFamily("legd_stage_latency_seconds", "Latency", {0.001, 0.01});
  h->Add({{"stage", "segment"}})->Observe(0.005);
  const std::string text = Expose(r);
  EXPECT_THAT(text, HasSubstr("legd_scans_total{source=\"sim\"} 3"));
  EXPECT_THAT(text, HasSubstr("legd_tracks 3"));
  EXPECT_THAT(text,
              HasSubstr("legd_stage_latency_seconds_bucket{stage=\"segment\",le=\"0.01\"} 1"));
  EXPECT_THAT(text,
              HasSubstr("legd_stage_latency_seconds_bucket{stage=\"segment\",le=\"0.001\"} 0"));
}

}  // namespace
}  // namespace legd::metrics
