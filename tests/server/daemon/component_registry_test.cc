#include "server/daemon/component_registry.h"

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd {
namespace {

TEST(ComponentRegistryTest, RecordsStateDetailAndTimeOfChange) {
  testing::FakeClock clock;
  auto metrics = metrics::CreateNullRegistry();
  ComponentRegistry r(&clock, metrics.get());
  const absl::Time t0 = clock.Now();
  r.Set("source", v1::COMPONENT_STATE_STARTING);
  clock.Advance(absl::Seconds(2));
  r.Set("source", v1::COMPONENT_STATE_RUNNING, "sim://");
  clock.Advance(absl::Seconds(3));
  // Same state and detail again: not a change, so `since` stays.
  r.Set("source", v1::COMPONENT_STATE_RUNNING, "sim://");
  r.Set("grpc_server", v1::COMPONENT_STATE_RUNNING);
  const auto snap = r.Snapshot();
  ASSERT_EQ(snap.size(), 2u);
  EXPECT_EQ(snap[0].name, "grpc_server");
  EXPECT_EQ(snap[1].name, "source");
  EXPECT_EQ(snap[1].state, v1::COMPONENT_STATE_RUNNING);
  EXPECT_EQ(snap[1].detail, "sim://");
  EXPECT_EQ(snap[1].since, t0 + absl::Seconds(2));
  EXPECT_EQ(r.Summary(), "grpc_server=RUNNING source=RUNNING");
}

TEST(ComponentRegistryTest, StateNames) {
  EXPECT_EQ(ComponentStateName(v1::COMPONENT_STATE_DEGRADED), "DEGRADED");
  EXPECT_EQ(ComponentStateName(v1::COMPONENT_STATE_DISABLED), "DISABLED");
}

}  // namespace
}  // namespace legd
