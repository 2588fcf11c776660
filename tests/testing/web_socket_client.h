#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"

struct mg_connection;

namespace legd::testing {

// A WebSocket client over civetweb's own (which sends "Host: <host>",
// without the port, and the given Origin), for tests of the live view.
class WebSocketClient {
 public:
  // Opens ws://host:port/path; an error when the server refuses the upgrade.
  static absl::StatusOr<std::unique_ptr<WebSocketClient>> Connect(const std::string& host,
                                                                  uint16_t port,
                                                                  const std::string& path,
                                                                  const std::string& origin);
  ~WebSocketClient();  // says goodbye with a close frame

  // The next text message, or nullopt after `timeout` or once closed.
  std::optional<std::string> Next(absl::Duration timeout);
  bool closed() const;

 private:
  WebSocketClient() = default;
  static int OnData(mg_connection* conn, int bits, char* data, size_t len, void* self);
  static void OnClose(const mg_connection* conn, void* self);

  mg_connection* conn_ = nullptr;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::string> messages_;  // guarded by mu_
  bool closed_ = false;               // guarded by mu_
};

}  // namespace legd::testing
