// The device address of a network sensor's URI, and millisecond parameters.

#include "base/source_uri.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd {
namespace {

using ::testing::HasSubstr;

SourceUri Uri(const std::string& text) {
  auto u = ParseSourceUri(text);
  EXPECT_TRUE(u.ok()) << u.status();
  return *u;
}

TEST(DeviceAddressTest, HostWithOrWithoutAPort) {
  const struct {
    const char* uri;
    const char* host;
    uint16_t port;
  } cases[] = {
      {"x://10.0.0.1", "10.0.0.1", 99},       {"x://10.0.0.1:2112", "10.0.0.1", 2112},
      {"x://lidar.local", "lidar.local", 99}, {"x://[fe80::1]", "fe80::1", 99},
      {"x://[fe80::1]:80", "fe80::1", 80},
  };
  for (const auto& c : cases) {
    auto a = DeviceAddress(Uri(c.uri), 99);
    ASSERT_TRUE(a.ok()) << c.uri << ": " << a.status();
    EXPECT_EQ(a->host, c.host) << c.uri;
    EXPECT_EQ(a->port, c.port) << c.uri;
  }
}

TEST(DeviceAddressTest, BadAddressesSayWhy) {
  const struct {
    const char* uri;
    const char* says;
  } cases[] = {
      {"x://10.0.0.1:0", "port 0"}, {"x://10.0.0.1:70000", "0..65535"}, {"x://fe80::1", "brackets"},
      {"x://:80", "empty host"},    {"x://[fe80::1", "unclosed"},
  };
  // ParseSourceUri refuses an empty path; a caller building one gets this.
  EXPECT_THAT(DeviceAddress(SourceUri{"x", "", {}}, 99).status().message(),
              HasSubstr("needs a host"));
  for (const auto& c : cases) {
    auto a = DeviceAddress(Uri(c.uri), 99);
    EXPECT_EQ(a.status().code(), absl::StatusCode::kInvalidArgument) << c.uri;
    EXPECT_THAT(a.status().message(), HasSubstr(c.says)) << c.uri;
  }
}

TEST(MillisecondsParamTest, InRangeOrNamed) {
  auto d = MillisecondsParam(Uri("x://h?t_ms=250"), "t_ms", absl::Seconds(1), 10, 1000);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(*d, absl::Milliseconds(250));
  d = MillisecondsParam(Uri("x://h"), "t_ms", absl::Seconds(1), 10, 1000);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(*d, absl::Seconds(1));
  d = MillisecondsParam(Uri("x://h?t_ms=5"), "t_ms", absl::Seconds(1), 10, 1000);
  EXPECT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(d.status().message(), HasSubstr("t_ms"));
}

}  // namespace
}  // namespace legd
