#include "client/status_text.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::client {
namespace {

using ::testing::HasSubstr;

v1::GetStatusResponse Sample() {
  v1::GetStatusResponse s;
  s.set_version("0.1.0");
  s.set_git_commit("abc");
  s.set_uptime_s(3725);
  s.mutable_config()->set_grpc_listen_address("127.0.0.1:50051");
  s.mutable_config()->set_metrics_listen_address("127.0.0.1:9464");
  auto* c = s.add_components();
  c->set_name("source");
  c->set_state(v1::COMPONENT_STATE_FAILED);
  c->set_detail("connection refused");
  return s;
}

TEST(StatusTextTest, HumanReadable) {
  const std::string text = FormatStatus(Sample());
  EXPECT_THAT(text, HasSubstr("legd 0.1.0 (abc)"));
  EXPECT_THAT(text, HasSubstr("up 1h02m05s"));
  EXPECT_THAT(text, HasSubstr("<built-in defaults>"));
  EXPECT_THAT(text, HasSubstr("http://127.0.0.1:9464/metrics"));
  EXPECT_THAT(text, HasSubstr("source"));
  EXPECT_THAT(text, HasSubstr("FAILED"));
  EXPECT_THAT(text, HasSubstr("connection refused"));
}

TEST(StatusTextTest, JsonUsesProtoFieldNamesOnOneLine) {
  const std::string json = FormatStatusJson(Sample());
  EXPECT_THAT(json, HasSubstr("\"uptime_s\":3725"));
  EXPECT_THAT(json, HasSubstr("\"COMPONENT_STATE_FAILED\""));
  EXPECT_THAT(json, HasSubstr("\"grpc_listen_address\":\"127.0.0.1:50051\""));
  EXPECT_EQ(json.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace legd::client
