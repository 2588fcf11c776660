#include "server/web/plaintext_guard.h"

#include "gtest/gtest.h"

namespace legd::web {
namespace {

using rpc::Access;

TEST(PlaintextGuardTest, WithoutTlsNothingChanges) {
  EXPECT_TRUE(CheckPlaintextExposure(false, Access::kControl, "ipv4:10.0.0.7:5000", true).ok());
}

TEST(PlaintextGuardTest, WithTlsRemotePeersGetNeitherControlsNorTokens) {
  const auto control = CheckPlaintextExposure(true, Access::kControl, "ipv4:10.0.0.7:5000", false);
  EXPECT_EQ(control.code(), absl::StatusCode::kPermissionDenied);
  EXPECT_NE(control.message().find("SSH tunnel"), std::string::npos) << control;
  EXPECT_EQ(CheckPlaintextExposure(true, Access::kRead, "ipv6:[2001:db8::1]:5000", true).code(),
            absl::StatusCode::kPermissionDenied);
  // Watching without a token, and stopping, stay open.
  EXPECT_TRUE(CheckPlaintextExposure(true, Access::kRead, "ipv4:10.0.0.7:5000", false).ok());
  EXPECT_TRUE(CheckPlaintextExposure(true, Access::kStop, "ipv4:10.0.0.7:5000", false).ok());
  EXPECT_TRUE(CheckPlaintextExposure(true, Access::kStop, "ipv4:10.0.0.7:5000", true).ok());
}

TEST(PlaintextGuardTest, WithTlsLoopbackKeepsEverything) {
  EXPECT_TRUE(CheckPlaintextExposure(true, Access::kControl, "ipv4:127.0.0.1:5000", true).ok());
  EXPECT_TRUE(CheckPlaintextExposure(true, Access::kControl, "ipv6:[::1]:5000", true).ok());
}

}  // namespace
}  // namespace legd::web
