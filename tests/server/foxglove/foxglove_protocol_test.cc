#include "server/foxglove/foxglove_protocol.h"

#include "absl/strings/escaping.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace legd::foxglove_ws {
namespace {

using nlohmann::json;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<recording::ChannelSpec> TwoChannels() {
  return {{"/scan", "foxglove.LaserScan", std::string("\x0a\x01x", 3)},
          {"/tf", "foxglove.FrameTransform", "abc"}};
}

TEST(FoxgloveProtocolTest, ServerInfoDeclaresNoCapabilities) {
  const json info = json::parse(ServerInfoJson("legd 1.2", "s1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "legd 1.2");
  EXPECT_EQ(info["sessionId"], "s1");
  EXPECT_TRUE(info["capabilities"].is_array());
  EXPECT_TRUE(info["capabilities"].empty());
}

TEST(FoxgloveProtocolTest, AdvertisesProtobufChannelsFromOne) {
  const json ad = json::parse(AdvertiseJson(TwoChannels()));
  EXPECT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 2u);
  const json& c = ad["channels"][0];
  EXPECT_EQ(c["id"], 1);
  EXPECT_EQ(c["topic"], "/scan");
  EXPECT_EQ(c["encoding"], "protobuf");
  EXPECT_EQ(c["schemaEncoding"], "protobuf");
  EXPECT_EQ(c["schemaName"], "foxglove.LaserScan");
  std::string schema;
  ASSERT_TRUE(absl::Base64Unescape(c["schema"].get<std::string>(), &schema));
  EXPECT_EQ(schema, std::string("\x0a\x01x", 3));
  EXPECT_EQ(ad["channels"][1]["id"], 2);
}

TEST(FoxgloveProtocolTest, MessageDataIsOpcodeSubscriptionTimeAndPayloadLittleEndian) {
  const std::string f = MessageDataFrame(0x01020304, 0x1122334455667788ull, "xyz");
  const std::string want("\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11xyz", 16);
  EXPECT_EQ(f, want);
  EXPECT_EQ(MessageDataFrame(0, 0, "").size(), 13u);
}

TEST(FoxgloveProtocolTest, SubscribeAndUnsubscribe) {
  ClientSession s(2);
  EXPECT_TRUE(
      s.HandleText(
           R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":2},{"id":7,"channelId":1}]})")
          .empty());
  EXPECT_EQ(s.SubscriptionOf(1), 0u);
  EXPECT_EQ(s.SubscriptionOf(0), 7u);
  EXPECT_TRUE(s.HandleText(R"({"op":"unsubscribe","subscriptionIds":[7]})").empty());
  EXPECT_FALSE(s.Subscribed(0));
  EXPECT_TRUE(s.Subscribed(1));
  // The id may be used again once free.
  EXPECT_TRUE(
      s.HandleText(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})").empty());
}

TEST(FoxgloveProtocolTest, BadRequestsGetAnErrorStatusAndTheRestStillApplies) {
  ClientSession s(2);
  const auto replies = s.HandleText(
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":9},{"id":2,"channelId":0},{"id":-1,"channelId":1},)"
      R"({"id":3,"channelId":1},{"id":3,"channelId":2},{"id":4,"channelId":1},{"channelId":2}]})");
  ASSERT_EQ(replies.size(), 6u);
  std::vector<std::string> messages;
  for (const std::string& r : replies) {
    const json j = json::parse(r);
    EXPECT_EQ(j["op"], "status");
    EXPECT_EQ(j["level"], 2);
    messages.push_back(j["message"]);
  }
  EXPECT_THAT(messages[0], HasSubstr("channel 9 is not advertised"));
  EXPECT_THAT(messages[1], HasSubstr("channel 0 is not advertised"));
  EXPECT_THAT(messages[2], HasSubstr("unsigned 32-bit"));
  EXPECT_THAT(messages[3], HasSubstr("id 3 is in use"));
  EXPECT_THAT(messages[4], HasSubstr("channel 1 is subscribed already"));
  EXPECT_EQ(s.SubscriptionOf(0), 3u);
  EXPECT_FALSE(s.Subscribed(1));

  for (const char* bad : {"not json", "[1]", R"({"op":7})", R"({"op":"subscribe"})",
                          R"({"op":"unsubscribe","subscriptionIds":5})",
                          R"({"op":"unsubscribe","subscriptionIds":[99]})",
                          R"({"op":"clientAdvertise","channels":[]})",
                          R"({"op":"getParameters","parameterNames":[]})"}) {
    const auto r = s.HandleText(bad);
    ASSERT_EQ(r.size(), 1u) << bad;
    EXPECT_EQ(json::parse(r[0])["level"], 2) << bad;
  }
  EXPECT_THAT(json::parse(s.HandleBinary())["message"].get<std::string>(),
              HasSubstr("client publishing"));
  // However long a request, a few errors answer it.
  std::string many = R"({"op":"subscribe","subscriptions":[)";
  for (int i = 0; i < 1000; ++i) many += i > 0 ? ",{}" : "{}";
  const auto capped = s.HandleText(many + "]}");
  ASSERT_EQ(capped.size(), 9u);
  EXPECT_THAT(json::parse(capped[8])["message"].get<std::string>(), HasSubstr("and 992 more"));
  EXPECT_EQ(s.SubscriptionOf(0), 3u);  // untouched by all that
}

}  // namespace
}  // namespace legd::foxglove_ws
