#include "server/metrics/prometheus/metrics_http_server.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/metrics/prometheus/prometheus_registry.h"
#include "tests/testing/daemon_process.h"

namespace legd::metrics {
namespace {

using ::testing::HasSubstr;

TEST(MetricsHttpServerTest, ServesOnAFreePortAndRefusesABusyOne) {
  PrometheusRegistry r;
  r.NewGaugeFamily("legd_test_value", "x")->Add({})->Set(7);
  auto server = MetricsHttpServer::Start("127.0.0.1:0", r);
  ASSERT_TRUE(server.ok()) << server.status();
  auto body = legd::testing::HttpGet("http://" + (*server)->listen_address() + "/metrics",
                                     absl::Seconds(5));
  ASSERT_TRUE(body.ok()) << body.status();
  EXPECT_THAT(*body, HasSubstr("legd_test_value 7"));
  auto second = MetricsHttpServer::Start((*server)->listen_address(), r);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace legd::metrics
