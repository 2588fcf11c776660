#include "server/daemon/component_registry.h"

#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd::daemon {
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

TEST(ComponentRegistryTest, EveryListenerHearsEachLoggedChangeUntilRemoved) {
  testing::FakeClock clock;
  auto metrics = metrics::CreateNullRegistry();
  ComponentRegistry r(&clock, metrics.get());
  std::vector<std::string> a, b;
  const int ida = r.AddChangeListener(
      [&](const ComponentRegistry::Entry& e) { a.push_back(e.name + "=" + e.detail); });
  const int idb = r.AddChangeListener(
      [&](const ComponentRegistry::Entry& e) { b.push_back(e.name + "=" + e.detail); });
  EXPECT_NE(ida, idb);
  r.Set("source", v1::COMPONENT_STATE_STARTING, "x");
  r.Set("source", v1::COMPONENT_STATE_RUNNING, "1 Hz");
  r.Set("source", v1::COMPONENT_STATE_RUNNING, "2 Hz");  // a running part's new rate: not logged
  r.RemoveChangeListener(ida);
  r.Set("source", v1::COMPONENT_STATE_FAILED, "gone");
  EXPECT_EQ(a, (std::vector<std::string>{"source=x", "source=1 Hz"}));
  EXPECT_EQ(b, (std::vector<std::string>{"source=x", "source=1 Hz", "source=gone"}));
}

TEST(ComponentRegistryTest, StateNames) {
  EXPECT_EQ(ComponentStateName(v1::COMPONENT_STATE_DEGRADED), "DEGRADED");
  EXPECT_EQ(ComponentStateName(v1::COMPONENT_STATE_DISABLED), "DISABLED");
}

}  // namespace
}  // namespace legd::daemon
