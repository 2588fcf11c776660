#include "drivers/r2000/pfsdp_reply.h"

#include <algorithm>

#include "drivers/r2000/scan_settings.h"
#include "gtest/gtest.h"

namespace legd::r2000 {
namespace {

TEST(PfsdpReplyTest, SuccessReturnsTheObject) {
  auto r = ParsePfsdpReply("request_handle_tcp", 200,
                           R"({"port":52712,"handle":"s1","error_code":0,"error_text":"success"})");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(*ReplyString(*r, "handle"), "s1");
  EXPECT_EQ(*ReplyNumber(*r, "port"), 52712);
  EXPECT_EQ(ReplyString(*r, "nope").status().code(), absl::StatusCode::kNotFound);
}

// Numbers from the device are checked as "!(v >= lo && v <= hi)", so NaN
// and infinities, which pass any "v < lo || v > hi", are refused.
TEST(PfsdpReplyTest, NonFiniteAndOutOfRangeNumbersAreRefused) {
  for (const char* bad :
       {R"("nan")", R"("NaN")", R"("inf")", R"("-inf")", R"("1e999")", R"("x")", "null", "[1]"}) {
    auto r = ParsePfsdpReply(
        "request_handle_tcp", 200,
        std::string(R"({"port":)") + bad + R"(,"error_code":0,"error_text":"success"})");
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(ReplyNumber(*r, "port").status().code(), absl::StatusCode::kDataLoss) << bad;
    EXPECT_EQ(ReplyInteger(*r, "port", 1, 65535).status().code(), absl::StatusCode::kDataLoss)
        << bad;
  }
  for (const char* bad : {"0", "65536", "-1", "80.5", R"("70000")"}) {
    auto r = ParsePfsdpReply(
        "request_handle_tcp", 200,
        std::string(R"({"port":)") + bad + R"(,"error_code":0,"error_text":"success"})");
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(ReplyInteger(*r, "port", 1, 65535).status().code(), absl::StatusCode::kDataLoss)
        << bad;
  }
  auto ok = ParsePfsdpReply("x", 200, R"({"port":"52712","error_code":0,"error_text":"success"})");
  EXPECT_EQ(*ReplyInteger(*ok, "port", 1, 65535), 52712);
}

TEST(PfsdpReplyTest, DeviceErrorsMapToStatusCodesAndKeepTheDevicesWords) {
  const struct {
    int code;
    absl::StatusCode status;
  } cases[] = {
      {100, absl::StatusCode::kInvalidArgument},    {110, absl::StatusCode::kInvalidArgument},
      {120, absl::StatusCode::kFailedPrecondition}, {130, absl::StatusCode::kInvalidArgument},
      {200, absl::StatusCode::kInvalidArgument},    {210, absl::StatusCode::kOutOfRange},
      {220, absl::StatusCode::kPermissionDenied},   {230, absl::StatusCode::kResourceExhausted},
      {240, absl::StatusCode::kResourceExhausted},  {333, absl::StatusCode::kInternal}};
  for (const auto& c : cases) {
    const std::string body =
        "{\"error_code\":" + std::to_string(c.code) + ",\"error_text\":\"because\"}";
    const auto r = ParsePfsdpReply("set_parameter", 200, body);
    EXPECT_EQ(r.status().code(), c.status) << c.code;
    EXPECT_NE(r.status().message().find("device error " + std::to_string(c.code)),
              std::string::npos);
    EXPECT_NE(r.status().message().find("because"), std::string::npos);
    EXPECT_NE(r.status().message().find("set_parameter"), std::string::npos);
  }
}

TEST(PfsdpReplyTest, MalformedRepliesAndHttpErrors) {
  EXPECT_EQ(ParsePfsdpReply("x", 404, "").status().code(), absl::StatusCode::kUnimplemented);
  EXPECT_EQ(ParsePfsdpReply("x", 405, "").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ParsePfsdpReply("x", 500, "").status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(ParsePfsdpReply("x", 200, "not json").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(ParsePfsdpReply("x", 200, "[1,2]").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(ParsePfsdpReply("x", 200, R"({"error_text":"success"})").status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(
      ParsePfsdpReply("x", 200, R"({"error_code":"0","error_text":"success"})").status().code(),
      absl::StatusCode::kDataLoss);
  EXPECT_EQ(ParsePfsdpReply("x", 200, R"({"error_code":0,"error_text":"meh"})").status().code(),
            absl::StatusCode::kDataLoss);
}

TEST(PfsdpReplyTest, ValuesAsTextFromStringsNumbersAndArrays) {
  const auto r = nlohmann::json::parse(R"({"a":"x","b":35,"c":["on","off"],"d":"12.5"})");
  EXPECT_EQ(*ReplyString(r, "a"), "x");
  EXPECT_EQ(*ReplyString(r, "b"), "35");
  EXPECT_EQ(*ReplyString(r, "c"), "on,off");
  EXPECT_EQ(*ReplyNumber(r, "d"), 12.5);
  EXPECT_EQ(ReplyNumber(r, "a").status().code(), absl::StatusCode::kDataLoss);
}

TEST(ScanSettingsTest, TheAllowedListAndTheSamplingRate) {
  EXPECT_EQ(AllowedSamplesPerScan().size(), 33u);
  // (device-protocols.md §A7 says all of them divide 25200; 480, 800, 1200,
  // 2400, 2800, 7200, 8400 and 16800 do not, so that is not checked.)
  EXPECT_TRUE(std::is_sorted(AllowedSamplesPerScan().begin(), AllowedSamplesPerScan().end()));
  EXPECT_TRUE(CheckScanSettings(35, 3600).ok());
  EXPECT_TRUE(CheckScanSettings(50, 5040).ok());  // exactly 252 kHz
  EXPECT_TRUE(CheckScanSettings(10, 25200).ok());
  EXPECT_FALSE(CheckScanSettings(9, 3600).ok());
  EXPECT_FALSE(CheckScanSettings(51, 3600).ok());
  EXPECT_FALSE(CheckScanSettings(35, 3601).ok());
  EXPECT_FALSE(CheckScanSettings(11, 25200).ok());
  EXPECT_FALSE(CheckScanSettings(20, 8400, 84000).ok());  // HD variant
  EXPECT_TRUE(CheckScanSettings(10, 8400, 84000).ok());
}

}  // namespace
}  // namespace legd::r2000
