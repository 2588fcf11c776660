#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "nlohmann/json.hpp"

struct mg_connection;
struct mg_request_info;

namespace legd::web {

// Small pieces of serving legd's HTTP listeners (the live view, the
// Foxglove connection) with civetweb.

// A whole reply, with legd's security headers, then the connection closes.
void Reply(mg_connection* conn, int code, const char* reason, const std::string& type,
           const std::string& body);
// `s` as an HTTP status and {"ok": ..., "error": ...} merged into `body`.
void ReplyJson(mg_connection* conn, const absl::Status& s, nlohmann::json body = {});
// A WebSocket handshake refused before the upgrade, as a plain reply;
// returns what civetweb's connect handler returns to refuse.
int RefuseUpgrade(const mg_connection* conn, const absl::Status& why);

// civetweb's own error replies (a malformed request, a WebSocket
// handshake it refuses), written as Reply writes ours: for its
// callbacks.http_error.
int ReplyHttpError(mg_connection* conn, int status, const char* message);
// civetweb 1.15 answers a handshake whose Sec-WebSocket-Key does not fit
// its buffer by dropping the connection without calling the close handler:
// a connect handler that keeps state must refuse such keys first (a
// proper key is 24 characters).
bool HandshakeKeyFits(const mg_connection* conn);

// Whether the request comes from no web page, or from one served by this
// address (Origin is Host over http or https). A page the developer has
// open elsewhere must not steer the robot through the browser (CSRF) or
// read its streams.
bool SameOrigin(const mg_connection* conn);

// The peer as gRPC names it ("ipv4:127.0.0.1:5000"), so the same loopback
// rule applies.
std::string PeerOf(const mg_request_info* ri);
// The request's Authorization header, if any.
std::optional<absl::string_view> Authorization(const mg_connection* conn);
// A query parameter, URL-decoded; empty when absent (or over 255 bytes).
std::string QueryParam(const mg_request_info* ri, const char* name);

}  // namespace legd::web
