#include "server/web/web_server.h"

#include <cstring>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "civetweb.h"
#include "drivers/net/socket.h"
#include "nlohmann/json.hpp"
#include "server/common/logging.h"
#include "server/config/host_port.h"
#include "server/rpc/request_validation.h"
#include "server/web/plaintext_guard.h"

namespace legd::embedded {
extern const unsigned char web_index_html[], web_app_js[], web_style_css[];
extern const size_t web_index_html_size, web_app_js_size, web_style_css_size;
}  // namespace legd::embedded

namespace legd::web {
namespace {

constexpr size_t kMaxBodyBytes = 4096;

struct Asset {
  const char* path;
  const char* type;
  const unsigned char* data;
  const size_t* size;
};

const Asset kAssets[] = {
    {"/", "text/html; charset=utf-8", embedded::web_index_html, &embedded::web_index_html_size},
    {"/index.html", "text/html; charset=utf-8", embedded::web_index_html, &embedded::web_index_html_size},
    {"/app.js", "text/javascript; charset=utf-8", embedded::web_app_js, &embedded::web_app_js_size},
    {"/style.css", "text/css; charset=utf-8", embedded::web_style_css, &embedded::web_style_css_size},
};

void Reply(mg_connection* conn, int code, const char* reason, const std::string& type, const std::string& body) {
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
            "X-Content-Type-Options: nosniff\r\nX-Frame-Options: DENY\r\n"
            "Content-Security-Policy: default-src 'self'; connect-src 'self'\r\nConnection: close\r\n\r\n",
            code, reason, type.c_str(), body.size());
  mg_write(conn, body.data(), body.size());
}

void ReplyJson(mg_connection* conn, const absl::Status& s, nlohmann::json body = {}) {
  static const struct {
    absl::StatusCode code;
    int http;
    const char* reason;
  } kMap[] = {{absl::StatusCode::kOk, 200, "OK"},
              {absl::StatusCode::kInvalidArgument, 400, "Bad Request"},
              {absl::StatusCode::kUnauthenticated, 401, "Unauthorized"},
              {absl::StatusCode::kPermissionDenied, 403, "Forbidden"},
              {absl::StatusCode::kNotFound, 404, "Not Found"},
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

// The peer as gRPC names it, so the same loopback rule applies.
std::string PeerOf(const mg_request_info* ri) {
  if (std::strchr(ri->remote_addr, ':') != nullptr) {
    return absl::StrCat("ipv6:[", ri->remote_addr, "]:", ri->remote_port);
  }
  return absl::StrCat("ipv4:", ri->remote_addr, ":", ri->remote_port);
}

// Requests from another web site: a page the developer has open elsewhere
// must not steer the robot through the browser (CSRF) or read the stream.
bool SameOrigin(const mg_connection* conn) {
  const char* origin = mg_get_header(conn, "Origin");
  if (origin == nullptr) return true;  // not a browser cross-origin request
  const char* host = mg_get_header(conn, "Host");
  return host != nullptr && (std::string(origin) == absl::StrCat("http://", host) ||
                             std::string(origin) == absl::StrCat("https://", host));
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

}  // namespace

struct WebServer::Viewer {
  const mg_connection* conn = nullptr;
  absl::Duration min_interval;
  std::mutex mu;
  std::condition_variable cv;
  std::shared_ptr<const std::string> pending;
  bool closed = false;
  bool ready = false;
  std::mutex write_mu;  // held while writing to conn; closing waits for it
  std::thread thread;
};

WebServer::WebServer(Options options, const rpc::AuthPolicy* auth, rpc::FollowingControlInterface* control,
                     const Clock* clock, metrics::Registry* m)
    : options_(std::move(options)),
      auth_(auth),
      control_(control),
      clock_(clock),
      viewers_gauge_(m->NewGaugeFamily("legd_web_viewers", "Browsers connected to the live view")->Add({})),
      sent_(m->NewCounterFamily("legd_web_frames_sent_total", "Live view frames sent to browsers")->Add({})),
      dropped_(m->NewCounterFamily("legd_web_frames_dropped_total",
                                   "Live view frames a browser missed (latest-wins)")->Add({})) {}

absl::StatusOr<std::unique_ptr<WebServer>> WebServer::Start(const Options& options, const rpc::AuthPolicy* auth,
                                                            rpc::FollowingControlInterface* control,
                                                            const Clock* clock, metrics::Registry* metrics) {
  auto hp = ParseHostPort(options.address);
  if (!hp.ok()) return hp.status();
  std::unique_ptr<WebServer> w(new WebServer(options, auth, control, clock, metrics));
  w->host_ = hp->host;
  const std::string ports = absl::StrCat(hp->host, ":", hp->port);
  const std::string threads = absl::StrCat(options.max_viewers + 4);
  const char* mg_options[] = {"listening_ports", ports.c_str(), "num_threads", threads.c_str(),
                              "request_timeout_ms", "2000", "websocket_timeout_ms", "2000", "enable_websocket_ping_pong", "yes",
                              "enable_keep_alive", "no", nullptr};
  mg_callbacks callbacks{};
  w->ctx_ = mg_start(&callbacks, w.get(), mg_options);
  if (w->ctx_ == nullptr) {
    return absl::UnavailableError(absl::StrCat("cannot serve the live view on ", options.address,
                                               ": address in use or not available"));
  }
  mg_set_request_handler(w->ctx_, "/api/", &WebServer::OnApi, w.get());
  mg_set_request_handler(w->ctx_, "/", &WebServer::OnPage, w.get());
  mg_set_websocket_handler(w->ctx_, "/ws", &WebServer::OnWsConnect, &WebServer::OnWsReady,
                           &WebServer::OnWsData, &WebServer::OnWsClose, w.get());
  mg_server_port port{};
  if (mg_get_server_ports(w->ctx_, 1, &port) < 1 || port.port <= 0) {
    mg_stop(w->ctx_);
    w->ctx_ = nullptr;
    return absl::UnavailableError("live view: civetweb bound no port");
  }
  w->port_ = static_cast<uint16_t>(port.port);
  w->listen_address_ = FormatHostPort(hp->host, w->port_);
  return w;
}

WebServer::~WebServer() {
  if (ctx_ == nullptr) return;
  // civetweb closes every WebSocket (OnWsClose ends its sender) and is
  // woken from its poll by a connection.
  net::StopWakingListener(host_, port_, [this] { mg_stop(ctx_); });
}

bool WebServer::WantsFrame() const {
  legd::MutexLock l(&mu_);
  // A quarter of slack: scans come at the rate's period with jitter, and a
  // scan 1 ms early must not be skipped (each browser's sender holds its
  // own rate exactly).
  return !viewers_.empty() && clock_->Now() - last_frame_ >= absl::Seconds(0.75 / options_.max_rate_hz);
}

size_t WebServer::viewers() const {
  legd::MutexLock l(&mu_);
  return viewers_.size();
}

void WebServer::Publish(std::string json) {
  auto frame = std::make_shared<const std::string>(std::move(json));
  legd::MutexLock l(&mu_);
  last_frame_ = clock_->Now();
  for (const auto& v : viewers_) {
    std::lock_guard<std::mutex> vl(v->mu);
    if (v->pending != nullptr) dropped_->Increment();
    v->pending = frame;
    v->cv.notify_one();
  }
}

int WebServer::OnPage(mg_connection* conn, void* /*self*/) {
  const mg_request_info* ri = mg_get_request_info(conn);
  if (std::strcmp(ri->request_method, "GET") != 0 && std::strcmp(ri->request_method, "HEAD") != 0) {
    Reply(conn, 405, "Method Not Allowed", "text/plain", "GET only\n");
    return 1;
  }
  for (const auto& a : kAssets) {
    if (std::strcmp(ri->local_uri, a.path) == 0) {
      Reply(conn, 200, "OK", a.type, std::string(reinterpret_cast<const char*>(a.data), *a.size));
      return 1;
    }
  }
  Reply(conn, 404, "Not Found", "text/plain", "not found\n");
  return 1;
}

int WebServer::OnApi(mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  const mg_request_info* ri = mg_get_request_info(conn);
  const std::string path = ri->local_uri;
  if (std::strcmp(ri->request_method, "POST") != 0) {
    Reply(conn, 405, "Method Not Allowed", "text/plain", "POST only\n");
    return 1;
  }
  // A custom header a cross-site form or fetch cannot send without a CORS
  // preflight (which legd never grants), and the same origin when given.
  if (mg_get_header(conn, "X-Legd-Request") == nullptr || !SameOrigin(conn)) {
    ReplyJson(conn, absl::PermissionDeniedError("cross-site request refused (X-Legd-Request header and same origin required)"));
    return 1;
  }
  if (ri->content_length > static_cast<long long>(kMaxBodyBytes)) {
    ReplyJson(conn, absl::InvalidArgumentError("request body too large"));
    return 1;
  }
  std::string body(kMaxBodyBytes, '\0');
  int n = 0, r;
  while (n < static_cast<int>(kMaxBodyBytes) && (r = mg_read(conn, &body[n], kMaxBodyBytes - n)) > 0) n += r;
  body.resize(n);
  const nlohmann::json req = body.empty() ? nlohmann::json::object() : nlohmann::json::parse(body, nullptr, false);
  if (req.is_discarded() || !req.is_object()) {
    ReplyJson(conn, absl::InvalidArgumentError("body must be a JSON object"));
    return 1;
  }
  const rpc::Access access = path == "/api/estop" ? rpc::Access::kStop : rpc::Access::kControl;
  if (absl::Status s = CheckPlaintextExposure(self->options_.tls_configured, access, PeerOf(ri),
                                              Authorization(conn).has_value());
      !s.ok()) {
    ReplyJson(conn, s);
    return 1;
  }
  if (absl::Status s = self->auth_->Check(access, PeerOf(ri), Authorization(conn)); !s.ok()) {
    ReplyJson(conn, s);
    return 1;
  }
  absl::Status s;
  if (path == "/api/lock") {
    if (req.contains("track_id") && req["track_id"].is_number_unsigned() && req["track_id"].get<uint64_t>() > 0) {
      s = self->control_->LockTrack(req["track_id"].get<uint64_t>());
    } else if (req.contains("nearest") && req["nearest"].is_boolean() && req["nearest"].get<bool>()) {
      s = self->control_->LockNearest();
    } else {
      s = absl::InvalidArgumentError("give track_id (a positive integer) or nearest: true");
    }
  } else if (path == "/api/release") {
    self->control_->Release();
  } else if (path == "/api/follow") {
    if (!req.contains("enabled") || !req["enabled"].is_boolean()) {
      s = absl::InvalidArgumentError("give enabled: true or false");
    } else {
      self->control_->SetEnabled(req["enabled"].get<bool>());
    }
  } else if (path == "/api/estop") {
    const auto reason = req.find("reason");
    s = self->control_->SetEmergencyStop(
        true, rpc::LogSafeReason(reason != req.end() && reason->is_string() ? reason->get<std::string>()
                                                                            : std::string("live view")));
  } else if (path == "/api/estop/clear") {
    (void)self->control_->SetEmergencyStop(false, "");
  } else {
    s = absl::NotFoundError(absl::StrCat("no such control: ", path));
  }
  const following::LockSnapshot lock = self->control_->Snapshot();
  ReplyJson(conn, s,
            {{"lock_state", following::LockStateName(lock.lock.state)},
             {"track_id", lock.lock.track_id},
             {"following_enabled", lock.following_enabled},
             {"emergency_stop", lock.emergency_stop}});
  return 1;
}

int WebServer::OnWsConnect(const mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  const mg_request_info* ri = mg_get_request_info(conn);
  if (!SameOrigin(conn)) return 1;
  // Browsers cannot set headers on a WebSocket: the token comes as ?token=.
  const std::string token = QueryParam(ri, "token");
  const std::string bearer = absl::StrCat("Bearer ", token);
  const std::optional<absl::string_view> authz =
      token.empty() ? std::nullopt : std::optional<absl::string_view>(bearer);
  if (!CheckPlaintextExposure(self->options_.tls_configured, rpc::Access::kRead, PeerOf(ri), authz.has_value()).ok() ||
      !self->auth_->Check(rpc::Access::kRead, PeerOf(ri), authz).ok()) {
    return 1;
  }
  double rate = self->options_.max_rate_hz;
  if (const std::string r = QueryParam(ri, "max_rate_hz"); !r.empty()) {
    double asked;
    if (!absl::SimpleAtod(r, &asked) || !(asked > 0)) return 1;
    rate = std::min(rate, asked);
  }
  auto v = std::make_shared<Viewer>();
  v->conn = conn;
  v->min_interval = absl::Seconds(1.0 / rate);
  legd::MutexLock l(&self->mu_);
  if (self->viewers_.size() >= self->options_.max_viewers) return 1;
  self->viewers_.push_back(v);
  self->viewers_gauge_->Set(static_cast<double>(self->viewers_.size()));
  return 0;
}

void WebServer::OnWsReady(mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  legd::MutexLock l(&self->mu_);
  for (const auto& v : self->viewers_) {
    if (v->conn == conn && !v->ready) {
      v->ready = true;
      v->thread = std::thread([self, v] { self->SendLoop(v); });
    }
  }
}

int WebServer::OnWsData(mg_connection* /*conn*/, int bits, char* /*data*/, size_t /*len*/, void* /*self*/) {
  // The page sends nothing but pings; a close frame ends the connection.
  return (bits & 0x0f) == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE ? 0 : 1;
}

void WebServer::OnWsClose(const mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  std::shared_ptr<Viewer> v;
  {
    legd::MutexLock l(&self->mu_);
    for (auto it = self->viewers_.begin(); it != self->viewers_.end(); ++it) {
      if ((*it)->conn == conn) {
        v = *it;
        self->viewers_.erase(it);
        break;
      }
    }
    self->viewers_gauge_->Set(static_cast<double>(self->viewers_.size()));
  }
  if (v == nullptr) return;
  {
    std::lock_guard<std::mutex> l(v->mu);
    v->closed = true;
    v->cv.notify_one();
  }
  // Wait out a write in progress; after this the sender never touches conn.
  { std::lock_guard<std::mutex> w(v->write_mu); }
  if (v->thread.joinable()) v->thread.join();
}

void WebServer::SendLoop(std::shared_ptr<Viewer> v) {
  absl::Time last_sent = absl::InfinitePast();
  while (true) {
    std::shared_ptr<const std::string> frame;
    {
      std::unique_lock<std::mutex> l(v->mu);
      v->cv.wait(l, [&] { return v->closed || v->pending != nullptr; });
      if (v->closed) return;
      const absl::Duration wait = last_sent + v->min_interval - clock_->Now();
      if (wait > absl::ZeroDuration()) {
        // Held back by the browser's rate; the newest frame wins meanwhile.
        v->cv.wait_for(l, absl::ToChronoMilliseconds(wait), [&] { return v->closed; });
        if (v->closed) return;
      }
      frame = std::move(v->pending);
    }
    std::lock_guard<std::mutex> w(v->write_mu);
    {
      std::lock_guard<std::mutex> l(v->mu);
      if (v->closed) return;
    }
    if (mg_websocket_write(const_cast<mg_connection*>(v->conn), MG_WEBSOCKET_OPCODE_TEXT, frame->data(),
                           frame->size()) <= 0) {
      return;  // the browser is gone; OnWsClose follows
    }
    sent_->Increment();
    last_sent = clock_->Now();
  }
}

}  // namespace legd::web
