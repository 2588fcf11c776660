#include "server/config/config_update.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "proto/status_details.h"

namespace legd::config {
namespace {

using ::testing::HasSubstr;

v1::DaemonConfig Running() {
  v1::DaemonConfig c;
  MaterializeDefaults(&c);
  return c;
}

google::protobuf::FieldMask Mask(std::initializer_list<const char*> paths) {
  google::protobuf::FieldMask m;
  for (const char* p : paths) m.add_paths(p);
  return m;
}

// The field a refusal's BadRequest names.
std::string FieldOf(const absl::Status& s) {
  const auto v = FieldViolationsOf(s);
  return v.empty() ? "" : v[0].first;
}

TEST(ConfigUpdateTest, ANamedLimitChangesAndNothingElse) {
  const v1::DaemonConfig running = Running();
  v1::DaemonConfig patch;
  patch.mutable_following()->mutable_controller()->set_max_linear_mps(0.6);
  patch.mutable_following()->mutable_controller()->set_safe_distance_m(1.4);  // not named: ignored
  auto u = MergeConfigUpdate(running, patch, Mask({"following.controller.max_linear_mps"}));
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->config.following().controller().max_linear_mps(), 0.6);
  EXPECT_EQ(u->config.following().controller().safe_distance_m(),
            running.following().controller().safe_distance_m());
  v1::DaemonConfig back = u->config;
  back.mutable_following()->mutable_controller()->set_max_linear_mps(
      running.following().controller().max_linear_mps());
  EXPECT_EQ(back.SerializeAsString(), running.SerializeAsString())
      << "only the named field changed";
  EXPECT_EQ(u->paths, std::vector<std::string>{"following.controller.max_linear_mps"});
  EXPECT_EQ(ValueText(u->config, "following.controller.max_linear_mps"), "0.6");
}

TEST(ConfigUpdateTest, ANamedFieldLeftUnsetReturnsToItsDefault) {
  v1::DaemonConfig running = Running();
  running.mutable_following()->mutable_controller()->set_max_linear_mps(0.4);
  auto u =
      MergeConfigUpdate(running, v1::DaemonConfig(), Mask({"following.controller.max_linear_mps"}));
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->config.following().controller().max_linear_mps(), 1.5);  // the schema's default
}

TEST(ConfigUpdateTest, ANamedMessageMergesTheFieldsSetInIt) {
  const v1::DaemonConfig running = Running();
  v1::DaemonConfig patch;
  patch.mutable_tracker()->set_leg_gate_mahalanobis(3.0);
  auto u = MergeConfigUpdate(running, patch, Mask({"tracker"}));
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->config.tracker().leg_gate_mahalanobis(), 3.0);
  EXPECT_EQ(u->config.tracker().map_size_m(), running.tracker().map_size_m());
}

TEST(ConfigUpdateTest, OnlyWhatTheDaemonReadsAfreshMayChange) {
  const v1::DaemonConfig running = Running();
  v1::DaemonConfig patch;
  patch.mutable_server()->set_grpc_address("0.0.0.0:1");
  patch.mutable_perception()->mutable_classifier()->set_score_threshold(0.9);
  for (const char* path :
       {"server.grpc_address", "perception.classifier.score_threshold", "perception", "source"}) {
    auto u = MergeConfigUpdate(running, patch, Mask({path}));
    ASSERT_FALSE(u.ok()) << path;
    EXPECT_EQ(u.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_EQ(FieldOf(u.status()), "update_mask") << path;
    EXPECT_THAT(u.status().message(), HasSubstr("cannot change while legd runs")) << path;
  }
  for (const char* path : {"", "following.no_such_field", "nope"}) {
    auto u = MergeConfigUpdate(running, patch, Mask({path}));
    ASSERT_FALSE(u.ok()) << path;
    EXPECT_EQ(FieldOf(u.status()), "update_mask") << path;
  }
  EXPECT_EQ(FieldOf(MergeConfigUpdate(running, patch, Mask({})).status()), "update_mask");
}

TEST(ConfigUpdateTest, FieldsFixedAtStartAreRefusedEvenInsideAWholeMessage) {
  const v1::DaemonConfig running = Running();
  v1::DaemonConfig patch = running;
  patch.mutable_tracker()->set_map_size_m(running.tracker().map_size_m() + 2);
  auto u = MergeConfigUpdate(running, patch, Mask({"tracker"}));
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(FieldOf(u.status()), "config.tracker.map_size_m");
  EXPECT_THAT(u.status().message(), HasSubstr("restart"));
  v1::DaemonConfig timeout;
  timeout.mutable_following()->mutable_controller()->set_setpoint_timeout_scan_periods(1.2);
  auto t = MergeConfigUpdate(running, timeout,
                             Mask({"following.controller.setpoint_timeout_scan_periods"}));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(FieldOf(t.status()), "config.following.controller.setpoint_timeout_scan_periods");
  // The same value again is no change, and passes.
  patch.mutable_tracker()->set_map_size_m(running.tracker().map_size_m());
  EXPECT_TRUE(MergeConfigUpdate(running, patch, Mask({"tracker"})).ok());
}

TEST(ConfigUpdateTest, AValueTheStartUpCheckRefusesIsRefusedNamingTheField) {
  v1::DaemonConfig patch;
  patch.mutable_following()->mutable_controller()->set_max_linear_mps(99);
  auto u = MergeConfigUpdate(Running(), patch, Mask({"following.controller.max_linear_mps"}));
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(FieldOf(u.status()), "config.following.controller.max_linear_mps");
  EXPECT_THAT(u.status().message(), HasSubstr("maximum"));
}

}  // namespace
}  // namespace legd::config
