#include "server/web/web_server.h"

#include <algorithm>
#include <cstring>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "civetweb.h"
#include "drivers/net/socket.h"
#include "google/protobuf/util/json_util.h"
#include "nlohmann/json.hpp"
#include "server/common/logging.h"
#include "server/common/secure_random.h"
#include "server/rpc/request_validation.h"
#include "server/web/civet_request.h"
#include "server/web/plaintext_guard.h"

namespace legd::embedded {
extern const unsigned char web_index_html[], web_app_js[], web_style_css[];
extern const size_t web_index_html_size, web_app_js_size, web_style_css_size;
}  // namespace legd::embedded

namespace legd::web {
namespace {

constexpr size_t kMaxBodyBytes = 4096;
// The whole body must arrive within this, however it trickles in: each
// mg_read may wait request_timeout_ms, so a client sending a byte at a time
// would otherwise hold a worker for hours.
constexpr absl::Duration kBodyDeadline = absl::Seconds(2);
constexpr size_t kTicketCapacity = 16;
constexpr absl::Duration kTicketLifetime = absl::Seconds(10);
// Where Start puts the CSRF secret in index.html.
constexpr char kCsrfPlaceholder[] = "@LEGD_CSRF_SECRET@";

struct Asset {
  const char* path;
  const char* type;
  const unsigned char* data;
  const size_t* size;
};

// index.html is served from WebServer::page_, with the secret in it.
const Asset kAssets[] = {
    {"/app.js", "text/javascript; charset=utf-8", embedded::web_app_js, &embedded::web_app_js_size},
    {"/style.css", "text/css; charset=utf-8", embedded::web_style_css,
     &embedded::web_style_css_size},
};

// The request's JSON object body (none: {}), read within kBodyDeadline.
// A control's body as the Following service's request message (proto
// JSON, unknown fields refused), so the page's controls are checked where
// the RPCs' are (rpc::FollowingCommands).
// protobuf's parser takes strings for booleans ("yes" among them); a
// control's flag must be a JSON true or false.
template <typename Request>
absl::StatusOr<Request> BodyAs(const nlohmann::json& body) {
  for (const auto& [key, value] : body.items()) {
    const google::protobuf::FieldDescriptor* f = Request::descriptor()->FindFieldByName(key);
    if (f == nullptr) f = Request::descriptor()->FindFieldByCamelcaseName(key);
    if (f != nullptr && f->type() == google::protobuf::FieldDescriptor::TYPE_BOOL &&
        !value.is_boolean()) {
      return absl::InvalidArgumentError(absl::StrCat(key, " must be true or false"));
    }
  }
  Request request;
  const auto parsed = google::protobuf::util::JsonStringToMessage(body.dump(), &request);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the body is no ", Request::descriptor()->full_name(), ": ", parsed.message().ToString()));
  }
  return request;
}

absl::StatusOr<nlohmann::json> ReadJsonBody(mg_connection* conn, const Clock* clock) {
  if (mg_get_request_info(conn)->content_length > static_cast<long long>(kMaxBodyBytes)) {
    return absl::InvalidArgumentError("request body too large");
  }
  const MonoTime deadline = clock->Monotonic() + kBodyDeadline;
  std::string body(kMaxBodyBytes, '\0');
  int n = 0, r;
  while (n < static_cast<int>(kMaxBodyBytes) &&
         (r = mg_read(conn, &body[n], kMaxBodyBytes - n)) > 0) {
    n += r;
    if (clock->Monotonic() > deadline) return absl::InvalidArgumentError("request body too slow");
  }
  body.resize(n);
  nlohmann::json req =
      body.empty() ? nlohmann::json::object() : nlohmann::json::parse(body, nullptr, false);
  if (req.is_discarded() || !req.is_object())
    return absl::InvalidArgumentError("body must be a JSON object");
  return req;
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

WebServer::WebServer(Options options, const rpc::AuthPolicy* auth,
                     rpc::FollowingControlInterface* control, const Clock* clock,
                     metrics::Registry* m)
    : options_(std::move(options)),
      auth_(auth),
      control_(control),
      commands_(control),
      clock_(clock),
      tickets_(clock, kTicketCapacity, kTicketLifetime),
      viewers_gauge_(
          m->NewGaugeFamily("legd_web_viewers", "Browsers connected to the live view")->Add({})),
      sent_(m->NewCounterFamily("legd_web_frames_sent_total", "Live view frames sent to browsers")
                ->Add({})),
      dropped_(m->NewCounterFamily("legd_web_frames_dropped_total",
                                   "Live view frames a browser missed (latest-wins)")
                   ->Add({})),
      encoder_(std::make_unique<FrameEncoder>(
          [this](std::string json) { Publish(std::move(json)); }, [this] { CountMissedByAll(); })) {
}

absl::StatusOr<std::unique_ptr<WebServer>> WebServer::Start(const Options& options,
                                                            const rpc::AuthPolicy* auth,
                                                            rpc::FollowingControlInterface* control,
                                                            const Clock* clock,
                                                            metrics::Registry* metrics) {
  ASSIGN_OR_RETURN(auto hp, ParseHostPort(options.address));
  std::unique_ptr<WebServer> w(new WebServer(options, auth, control, clock, metrics));
  w->host_ = hp.host;
  RETURN_IF_ERROR(w->PreparePage(hp));
  const std::string ports = absl::StrCat(hp.host, ":", hp.port);
  // A WebSocket holds its civetweb worker for its whole life, and viewers
  // are capped at max_viewers before the upgrade (OnWsConnect), so the
  // kReserveWorkers beyond them are never taken by a WebSocket. They serve
  // the page, the controls and /api/estop. A client that connects and sends
  // nothing holds one for request_timeout_ms at most, one that trickles a
  // body kBodyDeadline plus one more mg_read beyond that: while fewer than
  // kReserveWorkers such clients are connected, the e-stop gets a worker
  // at once (docs/live-view.md, Security).
  // Rejected instead: a second listener for the stop (another origin for
  // the page, and just as open to slow clients); a shorter
  // request_timeout_ms (civetweb bounds WebSocket writes by it as well, so
  // a browser on a slow link would lose its stream).
  const std::string threads = absl::StrCat(options.max_viewers + kReserveWorkers);
  const char* mg_options[] = {"listening_ports",
                              ports.c_str(),
                              "num_threads",
                              threads.c_str(),
                              "request_timeout_ms",
                              "2000",
                              "websocket_timeout_ms",
                              "2000",
                              "enable_websocket_ping_pong",
                              "yes",
                              "enable_keep_alive",
                              "no",
                              nullptr};
  mg_callbacks callbacks{};
  callbacks.begin_request = &WebServer::OnBeginRequest;
  callbacks.http_error = &WebServer::OnHttpError;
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
  w->listen_address_ = FormatHostPort(hp.host, w->port_);
  return w;
}

absl::Status WebServer::PreparePage(const HostPort& address) {
  ASSIGN_OR_RETURN(auto list, HostAllowList::ForListener(options_.allowed_hosts, address));
  hosts_ = std::move(list);
  // One secret per run rather than per page load. It keeps out requests
  // from pages that cannot read ours, and those cannot read a per-load
  // secret either: other sites are kept from reading the page by the
  // same-origin policy, and from posing as legd (DNS rebinding) by the Host
  // check. A page that can read ours could load a fresh copy for a fresh
  // secret, so per load would add nothing, and would cost a bounded set of
  // secrets with expiry, with old tabs losing their e-stop button.
  ASSIGN_OR_RETURN(auto secret, common::SecureRandomHex(32));
  csrf_secret_ = secret;
  page_ =
      absl::StrReplaceAll(absl::string_view(reinterpret_cast<const char*>(embedded::web_index_html),
                                            embedded::web_index_html_size),
                          {{kCsrfPlaceholder, csrf_secret_}});
  return absl::OkStatus();
}

WebServer::~WebServer() {
  encoder_.reset();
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
  return !viewers_.empty() &&
         clock_->Now() - last_frame_ >= absl::Seconds(0.75 / options_.max_rate_hz);
}

size_t WebServer::viewers() const {
  legd::MutexLock l(&mu_);
  return viewers_.size();
}

void WebServer::Publish(v1::ViewFrame frame) {
  {
    legd::MutexLock l(&mu_);
    last_frame_ = clock_->Now();
  }
  encoder_->Submit(std::move(frame));
}

void WebServer::CountMissedByAll() {
  legd::MutexLock l(&mu_);
  dropped_->Increment(static_cast<double>(viewers_.size()));
}

void WebServer::Publish(std::string json) {
  auto frame = std::make_shared<const std::string>(std::move(json));
  legd::MutexLock l(&mu_);
  for (const auto& v : viewers_) {
    std::lock_guard<std::mutex> vl(v->mu);
    if (v->pending != nullptr) dropped_->Increment();
    v->pending = frame;
    v->cv.notify_one();
  }
}

int WebServer::OnBeginRequest(mg_connection* conn) {
  // Before any handler, the WebSocket upgrade included.
  const auto* self = static_cast<const WebServer*>(mg_get_user_data(mg_get_context(conn)));
  if (self->hosts_.Allows(mg_get_header(conn, "Host"))) return 0;
  ReplyJson(
      conn,
      absl::PermissionDeniedError(
          "this server does not answer to that Host name (add it to server.web_allowed_hosts)"));
  return 1;
}

int WebServer::OnHttpError(mg_connection* conn, int status, const char* message) {
  return ReplyHttpError(conn, status, message);
}

int WebServer::OnPage(mg_connection* conn, void* self_ptr) {
  const auto* self = static_cast<const WebServer*>(self_ptr);
  const mg_request_info* ri = mg_get_request_info(conn);
  if (std::strcmp(ri->request_method, "GET") != 0 && std::strcmp(ri->request_method, "HEAD") != 0) {
    Reply(conn, 405, "Method Not Allowed", "text/plain", "GET only\n");
    return 1;
  }
  if (std::strcmp(ri->local_uri, "/") == 0 || std::strcmp(ri->local_uri, "/index.html") == 0) {
    Reply(conn, 200, "OK", "text/html; charset=utf-8", self->page_);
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
  if (absl::Status s = self->CheckFromPage(conn); !s.ok()) {
    ReplyJson(conn, s);
    return 1;
  }
  const absl::StatusOr<nlohmann::json> body = ReadJsonBody(conn, self->clock_);
  if (!body.ok()) {
    ReplyJson(conn, body.status());
    return 1;
  }
  const nlohmann::json& req = *body;
  if (path == "/api/stream-ticket") {
    self->IssueTicket(conn);
    return 1;
  }
  const rpc::Access access = path == "/api/estop" ? rpc::Access::kStop : rpc::Access::kControl;
  if (absl::Status s = self->Authorize(conn, access, Authorization(conn)); !s.ok()) {
    ReplyJson(conn, s);
    return 1;
  }
  absl::Status s;
  rpc::FollowingCommands& commands = self->commands_;
  if (path == "/api/lock") {
    auto request = BodyAs<v1::LockTargetRequest>(req);
    s = request.ok() ? commands.LockTarget(*request) : request.status();
  } else if (path == "/api/release") {
    commands.ReleaseTarget();
  } else if (path == "/api/follow") {
    auto request = BodyAs<v1::SetFollowingRequest>(req);
    // `enabled` is required here: an empty body must not switch following off.
    if (request.ok() && !req.contains("enabled")) {
      request = absl::InvalidArgumentError("give enabled: true or false");
    }
    if (request.ok()) commands.SetFollowing(*request);
    s = request.status();
  } else if (path == "/api/estop") {
    // Stops whatever the body holds; a body that is no request stops with
    // the page's reason, and is then reported.
    auto request = BodyAs<v1::EmergencyStopRequest>(req);
    v1::EmergencyStopRequest stop = request.ok() ? *request : v1::EmergencyStopRequest();
    if (stop.reason().empty()) stop.set_reason("live view");
    s = commands.EmergencyStop(stop);
    if (s.ok()) s = request.status();
  } else if (path == "/api/estop/clear") {
    commands.ClearEmergencyStop();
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

absl::Status WebServer::CheckFromPage(const mg_connection* conn) const {
  // X-Legd-Request: a custom header, which a cross-site form or fetch
  // cannot send without a CORS preflight (never granted); the same origin
  // when the browser names one; and the secret only the page carries.
  const char* secret = mg_get_header(conn, "X-Legd-Csrf");
  if (mg_get_header(conn, "X-Legd-Request") == nullptr || !SameOrigin(conn) || secret == nullptr ||
      !rpc::ConstantTimeEquals(secret, csrf_secret_)) {
    return absl::PermissionDeniedError(
        "cross-site request refused (the page's X-Legd-Request and X-Legd-Csrf headers and its own "
        "origin "
        "required; reload the page if legd restarted)");
  }
  return absl::OkStatus();
}

absl::Status WebServer::Authorize(const mg_connection* conn, rpc::Access access,
                                  const std::optional<absl::string_view>& authorization) const {
  const std::string peer = PeerOf(mg_get_request_info(conn));
  if (absl::Status s =
          CheckPlaintextExposure(options_.tls_configured, access, peer, authorization.has_value());
      !s.ok()) {
    return s;
  }
  return auth_->Check(access, peer, authorization);
}

void WebServer::IssueTicket(mg_connection* conn) {
  // The read authorization a stream needs, with the token in a header
  // where a WebSocket URL would otherwise have carried it.
  if (absl::Status s = Authorize(conn, rpc::Access::kRead, Authorization(conn)); !s.ok()) {
    ReplyJson(conn, s);
    return;
  }
  auto ticket = tickets_.Issue();
  if (!ticket.ok()) {
    ReplyJson(conn, ticket.status());
    return;
  }
  ReplyJson(conn, absl::OkStatus(), {{"ticket", *ticket}});
}

int WebServer::OnWsConnect(const mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<WebServer*>(self_ptr);
  const mg_request_info* ri = mg_get_request_info(conn);
  if (!SameOrigin(conn))
    return RefuseUpgrade(conn, absl::PermissionDeniedError("cross-site WebSocket refused"));
  if (!HandshakeKeyFits(conn))
    return RefuseUpgrade(conn, absl::InvalidArgumentError("bad Sec-WebSocket-Key"));
  // The stream's authorization ran when the ticket was issued.
  if (!self->tickets_.Redeem(QueryParam(ri, "ticket"))) {
    return RefuseUpgrade(conn,
                         absl::PermissionDeniedError(
                             "the live stream needs a fresh ticket from POST /api/stream-ticket"));
  }
  double rate = self->options_.max_rate_hz;
  if (const std::string r = QueryParam(ri, "max_rate_hz"); !r.empty()) {
    double asked;
    if (!absl::SimpleAtod(r, &asked) || !(asked > 0)) {
      return RefuseUpgrade(conn,
                           absl::InvalidArgumentError("max_rate_hz must be a positive number"));
    }
    rate = std::min(rate, asked);
  }
  auto v = std::make_shared<Viewer>();
  v->conn = conn;
  v->min_interval = absl::Seconds(1.0 / rate);
  {
    legd::MutexLock l(&self->mu_);
    // A connection civetweb reuses may have left an entry that never became
    // ready (a handshake civetweb dropped after this said yes).
    self->viewers_.erase(
        std::remove_if(self->viewers_.begin(), self->viewers_.end(),
                       [conn](const auto& x) { return x->conn == conn && !x->ready; }),
        self->viewers_.end());
    if (self->viewers_.size() < self->options_.max_viewers) {
      self->viewers_.push_back(v);
      self->viewers_gauge_->Set(static_cast<double>(self->viewers_.size()));
      return 0;
    }
  }
  // Refused before the upgrade, so the workers beyond max_viewers stay free
  // for plain requests (kReserveWorkers); written without mu_, which
  // Publish needs, since a slow client can stall the write.
  return RefuseUpgrade(
      conn, absl::ResourceExhaustedError(
                absl::StrCat("all ", self->options_.max_viewers, " live view slots are taken")));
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

int WebServer::OnWsData(mg_connection* /*conn*/, int bits, char* /*data*/, size_t /*len*/,
                        void* /*self*/) {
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
    if (mg_websocket_write(const_cast<mg_connection*>(v->conn), MG_WEBSOCKET_OPCODE_TEXT,
                           frame->data(), frame->size()) <= 0) {
      return;  // the browser is gone; OnWsClose follows
    }
    sent_->Increment();
    last_sent = clock_->Now();
  }
}

}  // namespace legd::web
