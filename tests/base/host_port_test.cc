#include "base/host_port.h"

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
  for (const char* bad :
       {"", "x", ":1", "x:", "x:65536", "x:+1", "x: 1", "::1:1", "[::1:1", "[]:1"}) {
    EXPECT_FALSE(ParseHostPort(bad).ok()) << bad;
  }
}

TEST(HostPortTest, ReadsHostHeaders) {
  const struct {
    const char* text;
    const char* host;
    std::optional<uint16_t> port;
  } kCases[] = {{"Robot-1.local", "Robot-1.local", std::nullopt},
                {"127.0.0.1:8080", "127.0.0.1", 8080},
                {"[::1]", "::1", std::nullopt},
                {"[fe80::1]:80", "fe80::1", 80}};
  for (const auto& c : kCases) {
    auto parsed = ParseHostMaybePort(c.text);
    ASSERT_TRUE(parsed.ok()) << c.text << ": " << parsed.status();
    EXPECT_EQ(parsed->host, c.host);
    EXPECT_EQ(parsed->port, c.port) << c.text;
  }
}

TEST(HostPortTest, RejectsWhatIsNotAHostHeader) {
  for (const char* bad : {"", "[]", "[", "::1", "[::1", "[::1]:", "x:", "x:99999", "a b", "a/b",
                          "http://x", "user@x", "x:80/", "[::g]", "x\r\nY: 1"}) {
    EXPECT_FALSE(ParseHostMaybePort(bad).ok()) << bad;
  }
}

TEST(HostPortTest, FormatsBack) {
  EXPECT_EQ(FormatHostPort("::1", 5), "[::1]:5");
  EXPECT_EQ(FormatHostPort("0.0.0.0", 9464), "0.0.0.0:9464");
}

}  // namespace
}  // namespace legd
