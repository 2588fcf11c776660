#include "client/result_json.h"

#include "gtest/gtest.h"

namespace legd::client {
namespace {

TEST(ResultJsonTest, OneLineInTheOrderGivenWithTheFieldsEscaped) {
  EXPECT_EQ(ResultJson({{"emergency_stop", true}, {"reason", "legctl: \"stop\"\n"}}),
            R"({"emergency_stop":true,"reason":"legctl: \"stop\"\n"})");
}

TEST(ResultJsonTest, BytesThatAreNotUtf8AreReplacedNotThrown) {
  EXPECT_EQ(ResultJson({{"reason", std::string("a\xff")}}), "{\"reason\":\"a\xEF\xBF\xBD\"}");
}

TEST(ResultJsonTest, AnErrorCarriesGrpcsCodeName) {
  EXPECT_EQ(ErrorJson(absl::NotFoundError("no track 7")),
            R"({"error":{"code":"NOT_FOUND","message":"no track 7"}})");
  EXPECT_EQ(ErrorJson(absl::UnavailableError("x")),
            R"({"error":{"code":"UNAVAILABLE","message":"x"}})");
}

}  // namespace
}  // namespace legd::client
