#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/recording/split_mcap_writer.h"

namespace legd::foxglove_ws {

// The Foxglove WebSocket protocol, subprotocol foxglove.websocket.v1
// (foxglove/ws-protocol, docs/spec.md as last published): JSON text
// messages with an "op", binary messages with a one-byte opcode, integers
// little-endian. legd is a plain publisher: it advertises its channels
// with protobuf schemas and takes subscribe and unsubscribe; it declares no
// capabilities (no client publishing, parameters, services or time).

inline constexpr char kSubprotocol[] = "foxglove.websocket.v1";

// {"op":"serverInfo"} with the server's name, no capabilities, and a
// session id that changes with every start (clients reset on a new one).
std::string ServerInfoJson(const std::string& name, const std::string& session_id);
// {"op":"advertise"}: channel i of `channels` has id i + 1, encoding and
// schemaEncoding "protobuf", its FileDescriptorSet in base64.
std::string AdvertiseJson(const std::vector<recording::ChannelSpec>& channels);
// {"op":"status"}: level 0 info, 1 warning, 2 error.
enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };
std::string StatusJson(StatusLevel level, const std::string& message);
// Message Data (opcode 0x01): the subscription id, the message's time in
// ns since the epoch, then its bytes.
std::string MessageDataFrame(uint32_t subscription_id, uint64_t timestamp_ns,
                             std::string_view payload);

// One client's subscriptions, from the text messages it sends. Pure.
class ClientSession {
 public:
  explicit ClientSession(size_t channels) : channels_(channels) {}

  // Handles one text message; what to answer (status messages). A
  // subscription to a channel that is not advertised, a second one to the
  // same channel, an id in use, malformed JSON and unsupported operations
  // are answered with an error status naming them (the first 8, then how
  // many more); the rest of a request still applies.
  std::vector<std::string> HandleText(std::string_view text);
  // A binary message from the client (client publishing, not offered).
  std::string HandleBinary() const;

  // The client's subscription id for channel index `channel`, if any.
  std::optional<uint32_t> SubscriptionOf(size_t channel) const;
  bool Subscribed(size_t channel) const { return SubscriptionOf(channel).has_value(); }

 private:
  const size_t channels_;
  std::map<uint32_t, size_t> channel_of_subscription_;
  std::map<size_t, uint32_t> subscription_of_channel_;
};

}  // namespace legd::foxglove_ws
