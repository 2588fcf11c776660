#include "bench/daemon_probe.h"

#include <unistd.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace legd::bench {
namespace {

TEST(DaemonProbeTest, QuantileIsTheNearestRank) {
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_EQ(Quantile({5, 1, 4, 2, 3}, 0.5), 3);
  EXPECT_EQ(Quantile({5, 1, 4, 2, 3}, 0.0), 1);
  EXPECT_EQ(Quantile({5, 1, 4, 2, 3}, 1.0), 5);
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_EQ(Quantile(hundred, 0.99), 99);  // not the maximum
  EXPECT_EQ(Quantile(hundred, 0.5), 50);
}

TEST(DaemonProbeTest, HistogramQuantileCountsOnlyTheWindowAndInterpolates) {
  const std::string b = "lat_bucket{le=\"";
  // Before the window: 100 observations below 1 ms, which must not count.
  const std::map<std::string, double> before = {
      {b + "0.001\"}", 100}, {b + "0.002\"}", 100}, {b + "0.004\"}", 100}, {b + "+Inf\"}", 100}};
  // In the window: 10 more below 1 ms, 10 in (1, 2] ms, none above.
  const std::map<std::string, double> after = {
      {b + "0.001\"}", 110}, {b + "0.002\"}", 120}, {b + "0.004\"}", 120}, {b + "+Inf\"}", 120}};
  EXPECT_NEAR(HistogramQuantile(before, after, "lat", 0.5), 0.001,
              1e-12);  // rank 10 of 20: the first bucket's top
  EXPECT_NEAR(HistogramQuantile(before, after, "lat", 0.75), 0.0015,
              1e-12);  // halfway through (1, 2] ms
  EXPECT_TRUE(std::isnan(HistogramQuantile(after, after, "lat", 0.5)));  // nothing counted
  EXPECT_TRUE(std::isnan(HistogramQuantile(before, after, "other", 0.5)));
}

TEST(DaemonProbeTest, ReadsThisProcesssCpuTimeAndMemory) {
  const double cpu0 = ProcessCpuSeconds(getpid());
  ASSERT_GE(cpu0, 0);
  // Burn CPU until the kernel's clock tick has counted some of it.
  volatile double x = 0;
  for (double cpu = cpu0; cpu <= cpu0; cpu = ProcessCpuSeconds(getpid())) {
    for (int i = 0; i < 1000000; ++i) x = x + std::sqrt(static_cast<double>(i));
  }
  EXPECT_GT(ProcessCpuSeconds(getpid()), cpu0);
  EXPECT_GT(ProcessResidentBytes(getpid()), 1 << 20);
}

TEST(DaemonProbeTest, AProcessThatIsNotThereReadsNegative) {
  EXPECT_LT(ProcessCpuSeconds(-1), 0);
  EXPECT_LT(ProcessResidentBytes(-1), 0);
}

}  // namespace
}  // namespace legd::bench
