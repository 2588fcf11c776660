#include "base/state_set.h"

#include <map>
#include <memory>

#include "gtest/gtest.h"

namespace legd::metrics {
namespace {

// Gauges by their labels, and how often the series were looked up.
class RecordingGauges final : public Family<Gauge> {
 public:
  struct Value final : Gauge {
    void Set(double v) override { value = v; }
    double value = -1;
  };
  Gauge* Add(const Labels& labels) override {
    ++lookups;
    auto& g = gauges[labels];
    if (!g) g = std::make_unique<Value>();
    return g.get();
  }
  double At(const std::string& component, const std::string& state) {
    return gauges.at({{"component", component}, {"state", state}})->value;
  }
  std::map<Labels, std::unique_ptr<Value>> gauges;
  int lookups = 0;
};

TEST(StateSetTest, TheCurrentStateIsOneAndTheOthersZero) {
  RecordingGauges family;
  StateSet set(&family, {{"component", "lidar"}}, {"running", "degraded", "failed"});
  set.Set("degraded");
  EXPECT_EQ(family.At("lidar", "running"), 0);
  EXPECT_EQ(family.At("lidar", "degraded"), 1);
  EXPECT_EQ(family.At("lidar", "failed"), 0);
  set.Set("failed");
  EXPECT_EQ(family.At("lidar", "degraded"), 0);
  EXPECT_EQ(family.At("lidar", "failed"), 1);
  set.Set("no such state");
  for (const char* s : {"running", "degraded", "failed"}) EXPECT_EQ(family.At("lidar", s), 0) << s;
}

TEST(StateSetTest, SeriesAreLookedUpOnceNotOnEverySet) {
  RecordingGauges family;
  StateSet set(&family, {{"component", "motors"}}, {"a", "b"});
  EXPECT_EQ(family.lookups, 2);
  for (int i = 0; i < 100; ++i) set.Set(i % 2 ? "a" : "b");
  EXPECT_EQ(family.lookups, 2);
  EXPECT_EQ(family.At("motors", "b"), 0);
  EXPECT_EQ(family.At("motors", "a"), 1);
}

}  // namespace
}  // namespace legd::metrics
