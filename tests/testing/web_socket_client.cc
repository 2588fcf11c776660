#include "tests/testing/web_socket_client.h"

#include "absl/strings/str_cat.h"
#include "civetweb.h"

namespace legd::testing {

absl::StatusOr<std::unique_ptr<WebSocketClient>> WebSocketClient::Connect(
    const std::string& host, uint16_t port, const std::string& path, const std::string& origin) {
  std::unique_ptr<WebSocketClient> c(new WebSocketClient());
  char error[256] = "";
  c->conn_ = mg_connect_websocket_client(host.c_str(), port, 0, error, sizeof(error), path.c_str(),
                                         origin.c_str(), &WebSocketClient::OnData,
                                         &WebSocketClient::OnClose, c.get());
  if (c->conn_ == nullptr)
    return absl::UnavailableError(absl::StrCat("ws://", host, ":", port, path, ": ", error));
  return c;
}

WebSocketClient::~WebSocketClient() {
  if (conn_ == nullptr) return;  // never connected
  // The server answers a close frame by closing the socket, which ends
  // civetweb's reader thread at once; mg_close_connection alone would wait
  // for its 2 s poll.
  mg_websocket_client_write(conn_, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, "", 0);
  {
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait_for(l, std::chrono::seconds(5), [this] { return closed_; });
  }
  mg_close_connection(conn_);
}

int WebSocketClient::OnData(mg_connection* /*conn*/, int bits, char* data, size_t len,
                            void* self_ptr) {
  auto* self = static_cast<WebSocketClient*>(self_ptr);
  if ((bits & 0x0f) == MG_WEBSOCKET_OPCODE_TEXT) {
    std::lock_guard<std::mutex> l(self->mu_);
    self->messages_.emplace_back(data, len);
    self->cv_.notify_all();
  }
  return 1;
}

void WebSocketClient::OnClose(const mg_connection* /*conn*/, void* self_ptr) {
  auto* self = static_cast<WebSocketClient*>(self_ptr);
  std::lock_guard<std::mutex> l(self->mu_);
  self->closed_ = true;
  self->cv_.notify_all();
}

std::optional<std::string> WebSocketClient::Next(absl::Duration timeout) {
  std::unique_lock<std::mutex> l(mu_);
  cv_.wait_for(l, absl::ToChronoMilliseconds(timeout),
               [this] { return closed_ || !messages_.empty(); });
  if (messages_.empty()) return std::nullopt;
  std::string m = std::move(messages_.front());
  messages_.pop_front();
  return m;
}

bool WebSocketClient::closed() const {
  std::lock_guard<std::mutex> l(mu_);
  return closed_;
}

}  // namespace legd::testing
