#include "server/common/logging.h"

#include "gtest/gtest.h"

namespace legd::common {
namespace {

TEST(LoggingTest, ParsesLevelsCaseInsensitively) {
  v1::LogLevel level = v1::LOG_LEVEL_UNSPECIFIED;
  ASSERT_TRUE(ParseLogLevel("debug", &level).ok());
  EXPECT_EQ(level, v1::LOG_LEVEL_DEBUG);
  ASSERT_TRUE(ParseLogLevel("WARN", &level).ok());
  EXPECT_EQ(level, v1::LOG_LEVEL_WARN);
  EXPECT_FALSE(ParseLogLevel("unspecified", &level).ok());
  EXPECT_FALSE(ParseLogLevel("", &level).ok());
  EXPECT_FALSE(ParseLogLevel("verbose", &level).ok());
}

TEST(LoggingTest, ComponentLoggersAreSharedAndFollowTheGlobalLevel) {
  auto a = GetLogger("test_component");
  EXPECT_EQ(a, GetLogger("test_component"));
  SetLogLevel(v1::LOG_LEVEL_ERROR);
  EXPECT_EQ(a->level(), spdlog::level::err);
  EXPECT_EQ(GetLogger("test_component_new")->level(), spdlog::level::err);
  SetLogLevel(v1::LOG_LEVEL_INFO);
}

}  // namespace
}  // namespace legd::common
