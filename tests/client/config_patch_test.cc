#include "client/config_patch.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::client {
namespace {

using ::testing::HasSubstr;

TEST(ConfigPatchTest, AssignmentsBecomeTheConfigAndItsMask) {
  auto r = ParseConfigAssignments(
      {"following.controller.max_linear_mps=0.8", "following.lock.occluded_timeout_s=4",
       "logging.level=LOG_LEVEL_DEBUG", "following.enabled_on_start=true"});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->config().following().controller().max_linear_mps(), 0.8);
  EXPECT_EQ(r->config().following().lock().occluded_timeout_s(), 4);
  EXPECT_EQ(r->config().logging().level(), v1::LOG_LEVEL_DEBUG);
  EXPECT_TRUE(r->config().following().enabled_on_start());
  ASSERT_EQ(r->update_mask().paths_size(), 4);
  EXPECT_EQ(r->update_mask().paths(0), "following.controller.max_linear_mps");
  EXPECT_FALSE(r->validate_only());
}

TEST(ConfigPatchTest, AStringNeedsNoQuotesButMayHaveThem) {
  auto plain = ParseConfigAssignments({"server.web_address=none"});
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_EQ(plain->config().server().web_address(), "none");
  auto quoted = ParseConfigAssignments({"server.web_address=\"127.0.0.1:0\""});
  ASSERT_TRUE(quoted.ok()) << quoted.status();
  EXPECT_EQ(quoted->config().server().web_address(), "127.0.0.1:0");
}

TEST(ConfigPatchTest, WhatDoesNotParseIsRefusedNamingIt) {
  EXPECT_THAT(ParseConfigAssignments({}).status().message(), HasSubstr("PATH=VALUE"));
  EXPECT_THAT(ParseConfigAssignments({"following.controller.max_linear_mps"}).status().message(),
              HasSubstr("not PATH=VALUE"));
  EXPECT_THAT(ParseConfigAssignments({"following.nope=1"}).status().message(),
              HasSubstr("not a field"));
  EXPECT_THAT(
      ParseConfigAssignments({"following.controller.max_linear_mps=fast"}).status().message(),
      HasSubstr("not a value for following.controller.max_linear_mps"));
}

TEST(ConfigPatchTest, GetShowsTheWholeConfigOrThePartAtAPath) {
  v1::DaemonConfig c;
  c.mutable_following()->mutable_controller()->set_max_linear_mps(0.7);
  c.mutable_server()->set_grpc_address("127.0.0.1:1");
  auto part = ConfigText(c, "following.controller.max_linear_mps");
  ASSERT_TRUE(part.ok());
  EXPECT_THAT(*part, HasSubstr("max_linear_mps: 0.7"));
  EXPECT_THAT(*part, ::testing::Not(HasSubstr("grpc_address")));
  auto all = ConfigText(c, "");
  ASSERT_TRUE(all.ok());
  EXPECT_THAT(*all, HasSubstr("grpc_address"));
  EXPECT_FALSE(ConfigText(c, "following.nope").ok());
}

}  // namespace
}  // namespace legd::client
