#include "server/foxglove/foxglove_protocol.h"

#include <cstring>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"

namespace legd::foxglove_ws {
namespace {

using nlohmann::json;

std::optional<uint32_t> Uint32(const json& j) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<int64_t>() >= 0))
    return std::nullopt;
  const uint64_t v = j.get<uint64_t>();
  if (v > UINT32_MAX) return std::nullopt;
  return static_cast<uint32_t>(v);
}

constexpr size_t kMaxReplies = 8;

std::string Error(const std::string& message) { return StatusJson(StatusLevel::kError, message); }

}  // namespace

std::string ServerInfoJson(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string AdvertiseJson(const std::vector<recording::ChannelSpec>& channels) {
  json list = json::array();
  for (size_t i = 0; i < channels.size(); ++i) {
    const recording::ChannelSpec& c = channels[i];
    list.push_back({{"id", i + 1},
                    {"topic", c.topic},
                    {"encoding", "protobuf"},
                    {"schemaName", c.schema_name},
                    {"schema", absl::Base64Escape(c.schema_data)},
                    {"schemaEncoding", "protobuf"}});
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string StatusJson(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

std::string MessageDataFrame(uint32_t subscription_id, uint64_t timestamp_ns,
                             std::string_view payload) {
  std::string out(13 + payload.size(), '\0');
  out[0] = 0x01;
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<char>((subscription_id >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<char>((timestamp_ns >> (8 * i)) & 0xff);
  if (!payload.empty()) std::memcpy(out.data() + 13, payload.data(), payload.size());
  return out;
}

std::vector<std::string> ClientSession::HandleText(std::string_view text) {
  const json msg = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (msg.is_discarded() || !msg.is_object() || !msg.contains("op") || !msg["op"].is_string()) {
    return {Error("not a foxglove.websocket.v1 message: want a JSON object with an \"op\"")};
  }
  const std::string op = msg["op"].get<std::string>();
  std::vector<std::string> replies;
  if (op == "subscribe") {
    const json& subs = msg.contains("subscriptions") ? msg["subscriptions"] : json();
    if (!subs.is_array()) return {Error("subscribe: \"subscriptions\" must be an array")};
    for (const json& s : subs) {
      const auto id = s.is_object() && s.contains("id") ? Uint32(s["id"]) : std::nullopt;
      const auto channel =
          s.is_object() && s.contains("channelId") ? Uint32(s["channelId"]) : std::nullopt;
      if (!id || !channel) {
        replies.push_back(Error(
            "subscribe: each subscription needs an \"id\" and a \"channelId\", unsigned 32-bit"));
      } else if (*channel == 0 || *channel > channels_) {
        replies.push_back(
            Error(absl::StrCat("subscribe: channel ", *channel, " is not advertised")));
      } else if (channel_of_subscription_.count(*id) != 0) {
        replies.push_back(Error(absl::StrCat("subscribe: subscription id ", *id, " is in use")));
      } else if (subscription_of_channel_.count(*channel - 1) != 0) {
        replies.push_back(
            Error(absl::StrCat("subscribe: channel ", *channel, " is subscribed already")));
      } else {
        channel_of_subscription_[*id] = *channel - 1;
        subscription_of_channel_[*channel - 1] = *id;
      }
    }
  } else if (op == "unsubscribe") {
    const json& ids = msg.contains("subscriptionIds") ? msg["subscriptionIds"] : json();
    if (!ids.is_array()) return {Error("unsubscribe: \"subscriptionIds\" must be an array")};
    for (const json& j : ids) {
      const auto id = Uint32(j);
      auto it = id ? channel_of_subscription_.find(*id) : channel_of_subscription_.end();
      if (it == channel_of_subscription_.end()) {
        replies.push_back(Error(absl::StrCat("unsubscribe: no subscription ", j.dump())));
        continue;
      }
      subscription_of_channel_.erase(it->second);
      channel_of_subscription_.erase(it);
    }
  } else {
    replies.push_back(
        Error(absl::StrCat("legd does not support \"", op, "\": it only publishes its channels")));
  }
  // One request answers with a few errors at most, however long it is.
  if (replies.size() > kMaxReplies) {
    const size_t more = replies.size() - kMaxReplies;
    replies.resize(kMaxReplies);
    replies.push_back(Error(absl::StrCat("and ", more, " more errors in that request")));
  }
  return replies;
}

std::string ClientSession::HandleBinary() const {
  return Error("legd takes no client messages (client publishing is not offered)");
}

std::optional<uint32_t> ClientSession::SubscriptionOf(size_t channel) const {
  auto it = subscription_of_channel_.find(channel);
  if (it == subscription_of_channel_.end()) return std::nullopt;
  return it->second;
}

}  // namespace legd::foxglove_ws
