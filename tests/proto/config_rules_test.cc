#include "proto/config_rules.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"

namespace legd {
namespace {

using ::testing::HasSubstr;

TEST(ConfigValidatorTest, DefaultConfigIsValid) {
  v1::DaemonConfig c;
  EXPECT_TRUE(ValidateConfig(c).ok());
  MaterializeDefaults(&c);
  EXPECT_TRUE(ValidateConfig(c).ok());
}

TEST(ConfigValidatorTest, UnsetSubMessagesAreCheckedAtTheirDefaults) {
  // An empty message still validates its defaults; a bad explicit value fails.
  v1::DaemonConfig c;
  c.mutable_server()->set_keepalive_time_s(0);
  const auto s = ValidateConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("server.keepalive_time_s: 0 is below the minimum 1"));
}

TEST(ConfigValidatorTest, BoundsAreInclusive) {
  v1::DaemonConfig c;
  c.mutable_heartbeat()->set_period_s(0);
  EXPECT_TRUE(ValidateConfig(c).ok());
  c.mutable_heartbeat()->set_period_s(3600);
  EXPECT_TRUE(ValidateConfig(c).ok());
  c.mutable_heartbeat()->set_period_s(3600.001);
  EXPECT_FALSE(ValidateConfig(c).ok());
}

TEST(ConfigValidatorTest, HostListEntriesAreHostsWithOptionalPorts) {
  v1::DaemonConfig c;
  c.mutable_server()->add_web_allowed_hosts("robot.local");
  c.mutable_server()->add_web_allowed_hosts("10.0.0.5:8080");
  c.mutable_server()->add_web_allowed_hosts("[fe80::1]");
  EXPECT_TRUE(ValidateConfig(c).ok());
  c.mutable_server()->add_web_allowed_hosts("http://robot.local/");
  const auto s = ValidateConfig(c);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("server.web_allowed_hosts[3]: 'http://robot.local/'"));
}

TEST(ConfigValidatorTest, MaterializeDefaultsKeepsExplicitValues) {
  v1::DaemonConfig c;
  c.mutable_server()->set_grpc_address("0.0.0.0:1");
  MaterializeDefaults(&c);
  EXPECT_EQ(c.server().grpc_address(), "0.0.0.0:1");
  EXPECT_TRUE(c.server().has_metrics_address());
  EXPECT_EQ(c.server().metrics_address(), "127.0.0.1:9464");
  EXPECT_TRUE(c.has_logging());
  EXPECT_TRUE(c.logging().has_level());
}

}  // namespace
}  // namespace legd
