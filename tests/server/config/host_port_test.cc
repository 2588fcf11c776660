#include "server/config/host_port.h"

#include "gtest/gtest.h"

namespace legd {
namespace {

TEST(HostPortTest, ParsesV4NamesAndV6) {
  auto a = ParseHostPort("127.0.0.1:50051");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 50051);
  auto b = ParseHostPort("[::1]:0");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->host, "::1");
  EXPECT_EQ(b->port, 0);
  auto c = ParseHostPort("legd.local:65535");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->port, 65535);
}

TEST(HostPortTest, Rejects) {
  for (const char* bad : {"", "x", ":1", "x:", "x:65536", "x:+1", "x: 1", "::1:1", "[::1:1", "[]:1"}) {
    EXPECT_FALSE(ParseHostPort(bad).ok()) << bad;
  }
}

TEST(HostPortTest, FormatsBack) {
  EXPECT_EQ(FormatHostPort("::1", 5), "[::1]:5");
  EXPECT_EQ(FormatHostPort("0.0.0.0", 9464), "0.0.0.0:9464");
}

}  // namespace
}  // namespace legd
