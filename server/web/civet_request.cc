#include "server/web/civet_request.h"

#include <cstring>

#include "absl/strings/str_cat.h"
#include "civetweb.h"

namespace legd::web {
namespace {

// On every reply, since Reply() writes them all, civetweb's own errors
// included (OnHttpError). No framing at all (X-Frame-Options for old
// browsers, frame-ancestors for new ones), so no other site can overlay the
// controls to steal a click; scripts, styles, fetches and the WebSocket
// from legd itself only.
constexpr char kSecurityHeaders[] =
    "X-Content-Type-Options: nosniff\r\nX-Frame-Options: DENY\r\n"
    "Content-Security-Policy: default-src 'self'; connect-src 'self'; frame-ancestors 'none'; "
    "base-uri 'none'; "
    "form-action 'none'\r\n";

}  // namespace

void Reply(mg_connection* conn, int code, const char* reason, const std::string& type,
           const std::string& body) {
  mg_printf(
      conn,
      "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n%s"
      "Connection: close\r\n\r\n",
      code, reason, type.c_str(), body.size(), kSecurityHeaders);
  mg_write(conn, body.data(), body.size());
}

void ReplyJson(mg_connection* conn, const absl::Status& s, nlohmann::json body) {
  static const struct {
    absl::StatusCode code;
    int http;
    const char* reason;
  } kMap[] = {{absl::StatusCode::kOk, 200, "OK"},
              {absl::StatusCode::kInvalidArgument, 400, "Bad Request"},
              {absl::StatusCode::kUnauthenticated, 401, "Unauthorized"},
              {absl::StatusCode::kPermissionDenied, 403, "Forbidden"},
              {absl::StatusCode::kNotFound, 404, "Not Found"},
              {absl::StatusCode::kResourceExhausted, 429, "Too Many Requests"},
              {absl::StatusCode::kUnavailable, 503, "Service Unavailable"},
              {absl::StatusCode::kDeadlineExceeded, 504, "Gateway Timeout"}};
  int http = 500;
  const char* reason = "Internal Server Error";
  for (const auto& m : kMap) {
    if (m.code == s.code()) {
      http = m.http;
      reason = m.reason;
    }
  }
  body["ok"] = s.ok();
  if (!s.ok()) body["error"] = std::string(s.message());
  Reply(conn, http, reason, "application/json", body.dump());
}

// A WebSocket handshake refused before the upgrade, as a plain reply.
int RefuseUpgrade(const mg_connection* conn, const absl::Status& why) {
  // civetweb hands the connect handler a const connection, but nothing has
  // been written to it yet and it closes once the handler refuses.
  ReplyJson(const_cast<mg_connection*>(conn), why);
  return 1;
}

int ReplyHttpError(mg_connection* conn, int status, const char* message) {
  // Civetweb's own would lack the security headers, and for a refused
  // handshake any headers at all (it writes them only while the connection
  // is still HTTP), and their Date header comes from gmtime(), which races
  // when two workers answer at once (ThreadSanitizer caught it in
  // web_server_test).
  Reply(conn, status, mg_get_response_code_text(conn, status), "text/plain",
        absl::StrCat(message, "\n"));
  return 0;
}

bool HandshakeKeyFits(const mg_connection* conn) {
  // Key and the 36-character GUID within civetweb's 100-byte buffer.
  const char* key = mg_get_header(conn, "Sec-WebSocket-Key");
  return key != nullptr && std::strlen(key) <= 60;
}

bool SameOrigin(const mg_connection* conn) {
  const char* origin = mg_get_header(conn, "Origin");
  if (origin == nullptr) return true;  // not a browser cross-origin request
  const char* host = mg_get_header(conn, "Host");
  return host != nullptr && (std::string(origin) == absl::StrCat("http://", host) ||
                             std::string(origin) == absl::StrCat("https://", host));
}

// The peer as gRPC names it, so the same loopback rule applies.
std::string PeerOf(const mg_request_info* ri) {
  if (std::strchr(ri->remote_addr, ':') != nullptr) {
    return absl::StrCat("ipv6:[", ri->remote_addr, "]:", ri->remote_port);
  }
  return absl::StrCat("ipv4:", ri->remote_addr, ":", ri->remote_port);
}

std::optional<absl::string_view> Authorization(const mg_connection* conn) {
  const char* h = mg_get_header(conn, "Authorization");
  if (h == nullptr) return std::nullopt;
  return absl::string_view(h);
}

std::string QueryParam(const mg_request_info* ri, const char* name) {
  if (ri->query_string == nullptr) return "";
  char buf[256];
  const int n = mg_get_var(ri->query_string, std::strlen(ri->query_string), name, buf, sizeof(buf));
  return n < 0 ? "" : std::string(buf, n);
}

}  // namespace legd::web
