#include <cmath>

#include "base/metrics.h"
#include "gtest/gtest.h"

namespace legd::metrics {
namespace {

// What code under test registers goes nowhere, but must always get a metric
// to call: names and labels a Prometheus registry would refuse, and the same
// family twice, included.
TEST(NullRegistryTest, EveryRegistrationGetsAUsableMetric) {
  auto r = CreateNullRegistry();
  for (const char* name : {"a_total", "not a valid name!", "", "a_total"}) {
    Counter* c = r->NewCounterFamily(name, "")->Add({{"k", "v"}, {"bad label!", ""}});
    ASSERT_NE(c, nullptr) << name;
    c->Increment();
    c->Increment(-5);  // a real counter must not go down; this one takes it
    Gauge* g = r->NewGaugeFamily(name, "help")->Add({});
    ASSERT_NE(g, nullptr) << name;
    g->Set(std::nan(""));
    Histogram* h = r->NewHistogramFamily(name, "", {2, 1})->Add({});  // buckets out of order
    ASSERT_NE(h, nullptr) << name;
    h->Observe(2);
  }
}

}  // namespace
}  // namespace legd::metrics
