#include "server/rpc/auth_policy.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/status_details.h"

namespace legd::rpc {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kToken[] = "0123456789abcdef-secret";
const std::optional<absl::string_view> kNone;

TEST(LoopbackPeerTest, RecognisesGrpcPeerStrings) {
  EXPECT_TRUE(IsLoopbackPeer("ipv4:127.0.0.1:5000"));
  EXPECT_TRUE(IsLoopbackPeer("ipv4:127.3.2.1:5000"));
  EXPECT_TRUE(IsLoopbackPeer("ipv6:[::1]:5000"));
  EXPECT_TRUE(IsLoopbackPeer("ipv6:[::ffff:127.0.0.1]:5000"));
  EXPECT_TRUE(IsLoopbackPeer("unix:/run/legd.sock"));
  EXPECT_FALSE(IsLoopbackPeer("ipv4:192.168.1.20:5000"));
  EXPECT_FALSE(IsLoopbackPeer("ipv4:10.127.0.1:5000"));
  EXPECT_FALSE(IsLoopbackPeer("ipv6:[fe80::1]:5000"));
  EXPECT_FALSE(IsLoopbackPeer("ipv6:[::ffff:10.0.0.1]:5000"));
  EXPECT_FALSE(IsLoopbackPeer(""));
}

TEST(ConstantTimeEqualsTest, ComparesWholeStrings) {
  EXPECT_TRUE(ConstantTimeEquals("abc", "abc"));
  EXPECT_TRUE(ConstantTimeEquals("", ""));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abd"));
  EXPECT_FALSE(ConstantTimeEquals("abc", "abcd"));
  EXPECT_FALSE(ConstantTimeEquals("abcd", "abc"));
  EXPECT_FALSE(ConstantTimeEquals("", "a"));
  // A prefix of the token is not the token.
  EXPECT_FALSE(ConstantTimeEquals(std::string("abc\0", 4), "abc"));
}

TEST(AuthPolicyTest, WithoutTokenControlIsLoopbackOnlyAndStopAlwaysAllowed) {
  AuthPolicy p;
  EXPECT_TRUE(p.Check(Access::kControl, "ipv4:127.0.0.1:1", kNone).ok());
  const absl::Status remote = p.Check(Access::kControl, "ipv4:192.168.0.9:1", kNone);
  EXPECT_EQ(remote.code(), absl::StatusCode::kPermissionDenied);
  EXPECT_THAT(remote.message(), HasSubstr("--auth_token_file"));
  EXPECT_EQ(ReasonOf(remote), "LOOPBACK_ONLY");
  EXPECT_TRUE(p.Check(Access::kRead, "ipv4:192.168.0.9:1", kNone).ok());
  EXPECT_TRUE(p.Check(Access::kStop, "ipv4:192.168.0.9:1", kNone).ok());
}

TEST(AuthPolicyTest, WithTokenEveryControlCallNeedsItLoopbackIncluded) {
  AuthPolicy p(kToken, false);
  const std::string good = absl::StrCat("Bearer ", kToken);
  EXPECT_TRUE(p.Check(Access::kControl, "ipv4:10.0.0.5:1", absl::string_view(good)).ok());
  EXPECT_EQ(p.Check(Access::kControl, "ipv4:127.0.0.1:1", kNone).code(),
            absl::StatusCode::kUnauthenticated);
  const absl::Status wrong =
      p.Check(Access::kControl, "ipv4:127.0.0.1:1", absl::string_view("Bearer nope"));
  EXPECT_EQ(wrong.code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(ReasonOf(wrong), "TOKEN_INVALID");
  EXPECT_EQ(ReasonOf(p.Check(Access::kControl, "ipv4:127.0.0.1:1", kNone)), "TOKEN_MISSING");
  EXPECT_THAT(wrong.message(), Not(HasSubstr(kToken)));
  EXPECT_EQ(p.Check(Access::kControl, "ipv4:127.0.0.1:1", absl::string_view(kToken)).code(),
            absl::StatusCode::kUnauthenticated)
      << "the Bearer scheme is required";
  EXPECT_TRUE(p.Check(Access::kRead, "ipv4:10.0.0.5:1", kNone).ok());
  EXPECT_TRUE(p.Check(Access::kStop, "ipv4:10.0.0.5:1", kNone).ok());
}

TEST(AuthPolicyTest, StreamsCanRequireTheTokenToo) {
  AuthPolicy p(kToken, true);
  EXPECT_EQ(p.Check(Access::kRead, "ipv4:127.0.0.1:1", kNone).code(),
            absl::StatusCode::kUnauthenticated);
  const std::string good = absl::StrCat("Bearer ", kToken);
  EXPECT_TRUE(p.Check(Access::kRead, "ipv4:127.0.0.1:1", absl::string_view(good)).ok());
  EXPECT_TRUE(p.Check(Access::kStop, "ipv4:127.0.0.1:1", kNone).ok());
}

class TokenFileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& text, mode_t mode) {
    char tmpl[] = "/tmp/legd-token-XXXXXX";
    const int fd = mkstemp(tmpl);
    EXPECT_GE(fd, 0);
    close(fd);
    path_ = tmpl;
    std::ofstream(path_) << text;
    chmod(path_.c_str(), mode);
    return path_;
  }
  void TearDown() override {
    if (!path_.empty()) std::remove(path_.c_str());
  }
  v1::ServerConfig Config(const std::string& path) {
    v1::ServerConfig c;
    c.set_auth_token_file(path);
    return c;
  }
  std::string path_;
};

TEST_F(TokenFileTest, ReadsTheFirstLineOfAPrivateFile) {
  auto p = AuthPolicy::FromConfig(Config(Write(absl::StrCat(kToken, "\n# comment\n"), 0600)));
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_TRUE(p->has_token());
  const std::string good = absl::StrCat("Bearer ", kToken);
  EXPECT_TRUE(p->Check(Access::kControl, "ipv4:127.0.0.1:1", absl::string_view(good)).ok());
}

TEST_F(TokenFileTest, RefusesAFileOthersCanRead) {
  auto p = AuthPolicy::FromConfig(Config(Write(kToken, 0644)));
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_THAT(p.status().message(), HasSubstr("chmod 600"));
  EXPECT_THAT(p.status().message(), Not(HasSubstr(kToken)));
}

TEST_F(TokenFileTest, AcceptsAGroupReadableFileAsPlatformsMountSecrets) {
  EXPECT_TRUE(AuthPolicy::FromConfig(Config(Write(kToken, 0440))).ok());
  EXPECT_EQ(AuthPolicy::FromConfig(Config(Write(kToken, 0660))).status().code(),
            absl::StatusCode::kPermissionDenied)
      << "a group that can write the token can replace it";
}

TEST_F(TokenFileTest, RefusesShortTokensAndMissingFiles) {
  auto shortp = AuthPolicy::FromConfig(Config(Write("short\n", 0600)));
  EXPECT_EQ(shortp.status().code(), absl::StatusCode::kInvalidArgument);
  auto missing = AuthPolicy::FromConfig(Config("/nonexistent/legd-token"));
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/legd-token"));
}

TEST_F(TokenFileTest, NoFileMeansNoToken) {
  auto p = AuthPolicy::FromConfig(v1::ServerConfig());
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p->has_token());
}

}  // namespace
}  // namespace legd::rpc
