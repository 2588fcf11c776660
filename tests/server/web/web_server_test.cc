#include "server/web/web_server.h"

#include <sys/socket.h>

#include <cerrno>
#include <regex>

#include "absl/strings/str_cat.h"
#include "base/metrics.h"
#include "drivers/net/socket.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/http_request.h"
#include "tests/testing/web_socket_client.h"

namespace legd::web {
namespace {

using legd::testing::HttpRequest;
using legd::testing::HttpResponse;
using legd::testing::WebSocketClient;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

constexpr char kToken[] = "0123456789abcdef-token";

// Records every control it is given; civetweb's workers call it.
class FakeControl final : public rpc::FollowingControlInterface {
 public:
  absl::Status LockTrack(uint64_t id) override {
    Record(absl::StrCat("lock ", id));
    return absl::OkStatus();
  }
  absl::Status LockNearest() override {
    Record("lock nearest");
    return absl::OkStatus();
  }
  void Release() override { Record("release"); }
  void SetEnabled(bool on) override { Record(on ? "follow on" : "follow off"); }
  absl::Status SetEmergencyStop(bool on, const std::string& reason) override {
    Record(on ? "estop " + reason : "estop clear");
    return absl::OkStatus();
  }
  following::LockSnapshot Snapshot() const override { return {}; }

  std::vector<std::string> calls() const {
    std::lock_guard<std::mutex> l(mu_);
    return calls_;
  }

 private:
  void Record(std::string call) {
    std::lock_guard<std::mutex> l(mu_);
    calls_.push_back(std::move(call));
  }
  mutable std::mutex mu_;
  std::vector<std::string> calls_;
};

struct ControlCall {
  const char* path;
  const char* body;
  const char* call;  // what FakeControl records
};
const ControlCall kControls[] = {{"/api/lock", R"({"nearest": true})", "lock nearest"},
                                 {"/api/release", "{}", "release"},
                                 {"/api/follow", R"({"enabled": true})", "follow on"},
                                 {"/api/estop", R"({"reason": "test"})", "estop test"},
                                 {"/api/estop/clear", "{}", "estop clear"}};

// `request` as written, on a fresh connection, and the whole reply (legd
// closes every connection after one reply): for requests curl will not send.
absl::StatusOr<HttpResponse> RawExchange(uint16_t port, const std::string& request) {
  auto fd = net::ConnectTcp("127.0.0.1", port, absl::Seconds(5));
  if (!fd.ok()) return fd.status();
  if (send(fd->get(), request.data(), request.size(), MSG_NOSIGNAL) !=
      static_cast<ssize_t>(request.size())) {
    return absl::UnavailableError("send failed");
  }
  std::string reply;
  char buf[4096];
  while (true) {
    auto readable = net::WaitReadable(fd->get(), absl::Seconds(5));
    if (!readable.ok() || !*readable) return absl::DeadlineExceededError("no reply");
    const ssize_t n = recv(fd->get(), buf, sizeof(buf), 0);
    if (n <= 0) break;
    reply.append(buf, n);
  }
  HttpResponse r;
  const size_t end = reply.find("\r\n\r\n");
  if (reply.size() < 12 || end == std::string::npos)
    return absl::DataLossError("no HTTP reply: " + reply);
  r.status = std::stol(reply.substr(9, 3));
  r.headers = reply.substr(0, end);
  r.body = reply.substr(end + 4);
  return r;
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::string& b) {
  a.push_back(b);
  return a;
}

// legd on 127.0.0.1, port 0, with a fake FollowingRunner.
class WebServerTest : public ::testing::Test {
 protected:
  void Start(rpc::AuthPolicy auth = rpc::AuthPolicy()) {
    auth_ = std::move(auth);
    WebServer::Options o;
    o.address = "127.0.0.1:0";
    auto w = WebServer::Start(o, &auth_, &control_, &clock_, metrics_.get());
    ASSERT_TRUE(w.ok()) << w.status();
    server_ = std::move(*w);
    port_ = ParseHostPort(server_->listen_address())->port;
    base_ = absl::StrCat("http://", server_->listen_address());
    auto page = HttpRequest("GET", base_ + "/");
    ASSERT_TRUE(page.ok()) << page.status();
    secret_ = SecretIn(page->body);
    ASSERT_FALSE(secret_.empty()) << page->body;
  }

  static std::string SecretIn(const std::string& page) {
    std::smatch m;
    static const std::regex meta(R"re(<meta name="legd-csrf" content="([0-9a-f]{64})">)re");
    return std::regex_search(page, m, meta) ? m[1].str() : "";
  }

  // What the page sends with every POST.
  std::vector<std::string> PageHeaders() const {
    return {absl::StrCat("Host: ", server_->listen_address()), absl::StrCat("Origin: ", base_),
            "X-Legd-Request: 1", absl::StrCat("X-Legd-Csrf: ", secret_)};
  }
  // The same from a page under another name that resolves to loopback.
  std::vector<std::string> RebindingHeaders() const {
    const std::string evil = absl::StrCat("evil.example:", port_);
    return {"Host: " + evil, "Origin: http://" + evil, "X-Legd-Request: 1",
            "X-Legd-Csrf: " + secret_};
  }

  absl::StatusOr<HttpResponse> Post(const std::string& path,
                                    const std::vector<std::string>& headers,
                                    const std::string& body = "{}") const {
    return HttpRequest("POST", base_ + path, headers, body);
  }
  // Every control with `headers`; each must be answered with `status`.
  void PostEveryControl(const std::vector<std::string>& headers, long status) const {
    for (const ControlCall& c : kControls) {
      auto r = Post(c.path, headers, c.body);
      ASSERT_TRUE(r.ok()) << r.status();
      EXPECT_EQ(r->status, status) << c.path << " with " << headers.back() << ": " << r->body;
    }
  }
  // A WebSocket handshake; a refused one is a plain HTTP reply.
  absl::StatusOr<HttpResponse> Upgrade(const std::string& path,
                                       const std::vector<std::string>& headers) const {
    std::vector<std::string> h = headers;
    h.insert(h.end(), {"Upgrade: websocket", "Connection: Upgrade",
                       "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Version: 13"});
    return HttpRequest("GET", base_ + path, h, "", absl::Seconds(5));
  }

  std::string Ticket(const std::vector<std::string>& headers) const {
    auto r = Post("/api/stream-ticket", headers);
    if (!r.ok() || r->status != 200) return "";
    return nlohmann::json::parse(r->body).value("ticket", "");
  }
  std::string Ticket() const { return Ticket(PageHeaders()); }

  // civetweb's client sends "Host: 127.0.0.1", without the port.
  absl::StatusOr<std::unique_ptr<WebSocketClient>> OpenStream(const std::string& ticket) const {
    return WebSocketClient::Connect("127.0.0.1", port_, "/ws?ticket=" + ticket, "http://127.0.0.1");
  }

  RealClock clock_;
  FakeControl control_;
  rpc::AuthPolicy auth_;
  std::unique_ptr<metrics::Registry> metrics_ = metrics::CreateNullRegistry();
  std::unique_ptr<WebServer> server_;  // last: stops first
  uint16_t port_ = 0;
  std::string base_;
  std::string secret_;
};

TEST_F(WebServerTest, RebindingRequestsReachNoControl) {
  Start();
  // From loopback, Origin equal to Host, and even the page's secret: only
  // the name in Host gives the rebinding page away.
  PostEveryControl(RebindingHeaders(), 403);
  EXPECT_THAT(control_.calls(), IsEmpty());
}

TEST_F(WebServerTest, RebindingPageGetsNeitherThePageNorTheStream) {
  Start();
  auto page = HttpRequest("GET", base_ + "/", RebindingHeaders());
  ASSERT_TRUE(page.ok()) << page.status();
  EXPECT_EQ(page->status, 403);
  EXPECT_THAT(page->body, Not(HasSubstr(secret_)));
  for (const char* asset : {"/index.html", "/app.js", "/style.css"}) {
    EXPECT_EQ(HttpRequest("GET", base_ + asset, RebindingHeaders())->status, 403) << asset;
  }
  EXPECT_EQ(Post("/api/stream-ticket", RebindingHeaders())->status, 403);
  const std::string ticket = Ticket();
  ASSERT_FALSE(ticket.empty());
  auto ws = Upgrade("/ws?ticket=" + ticket, RebindingHeaders());
  ASSERT_TRUE(ws.ok()) << ws.status();
  EXPECT_EQ(ws->status, 403);
  EXPECT_EQ(server_->viewers(), 0u);
  // Refused on the Host alone, before the ticket was looked at.
  EXPECT_TRUE(OpenStream(ticket).ok());
}

TEST_F(WebServerTest, NoHostIsRefused) {
  Start();
  auto page = HttpRequest("GET", base_ + "/", {"Host:"});
  ASSERT_TRUE(page.ok()) << page.status();
  EXPECT_EQ(page->status, 403);
  auto stop = Post("/api/estop", std::vector<std::string>{"Host:", "X-Legd-Request: 1",
                                                          "X-Legd-Csrf: " + secret_});
  ASSERT_TRUE(stop.ok()) << stop.status();
  EXPECT_EQ(stop->status, 403);
  EXPECT_THAT(control_.calls(), IsEmpty());
}

TEST_F(WebServerTest, LoopbackNamesAndTheBoundAddressAreServed) {
  Start();
  for (const std::string& host :
       {server_->listen_address(), std::string("127.0.0.1"), std::string("localhost"),
        absl::StrCat("localhost:", port_), std::string("[::1]:9000")}) {
    auto page = HttpRequest("GET", base_ + "/", {"Host: " + host});
    ASSERT_TRUE(page.ok()) << page.status();
    EXPECT_EQ(page->status, 200) << host;
  }
}

TEST_F(WebServerTest, ControlsNeedThePagesSecret) {
  Start();
  std::string wrong = secret_;
  wrong.back() = wrong.back() == '0' ? '1' : '0';
  const std::string host = absl::StrCat("Host: ", server_->listen_address());
  const std::vector<std::vector<std::string>> refused = {
      {host, "X-Legd-Request: 1"},                           // no secret
      {host, "X-Legd-Request: 1", "X-Legd-Csrf: " + wrong},  // a wrong one
      {host, "X-Legd-Request: 1", "X-Legd-Csrf: "},          // an empty one
      {host, "X-Legd-Csrf: " + secret_},                     // no X-Legd-Request
      {host, "Origin: http://evil.example", "X-Legd-Request: 1",
       "X-Legd-Csrf: " + secret_},  // other origin
  };
  for (const auto& headers : refused) PostEveryControl(headers, 403);
  EXPECT_THAT(control_.calls(), IsEmpty());
}

TEST_F(WebServerTest, ControlsFromThePageWork) {
  Start();
  PostEveryControl(PageHeaders(), 200);
  EXPECT_THAT(control_.calls(),
              ElementsAre("lock nearest", "release", "follow on", "estop test", "estop clear"));
}

// The page's bodies are the Following service's request messages, checked
// as the RPCs are (rpc::FollowingCommands): a bad one reaches no control,
// and the answer names what is wrong.
TEST_F(WebServerTest, BadControlBodiesAreRefusedAsTheRpcsRefuseThem) {
  Start();
  struct Bad {
    const char* path;
    const char* body;
    const char* named;
  };
  for (const Bad& b :
       {Bad{"/api/lock", "{}", "target"}, Bad{"/api/lock", R"({"track_id": 0})", "track_id"},
        Bad{"/api/lock", R"({"track_id": -3})", "LockTargetRequest"},
        Bad{"/api/lock", R"({"nearst": true})", "LockTargetRequest"},
        Bad{"/api/lock", R"({"nearest": false})", "nearest"}, Bad{"/api/follow", "{}", "enabled"},
        Bad{"/api/follow", R"({"enabled": "yes"})", "enabled"}}) {
    auto r = Post(b.path, PageHeaders(), b.body);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->status, 400) << b.path << " " << b.body << ": " << r->body;
    EXPECT_THAT(r->body, ::testing::HasSubstr(b.named)) << b.path << " " << b.body;
  }
  EXPECT_TRUE(control_.calls().empty()) << "a refused body reached following";
  // An e-stop stops whatever its body holds, then says what was wrong.
  auto stop = Post("/api/estop", PageHeaders(), R"({"reason": 5})");
  ASSERT_TRUE(stop.ok()) << stop.status();
  EXPECT_EQ(stop->status, 400) << stop->body;
  EXPECT_THAT(control_.calls(), ElementsAre("estop live view"));
}

TEST_F(WebServerTest, ControlsStillNeedTheTokenWhenOneIsSet) {
  Start(rpc::AuthPolicy(kToken, /*streams_need_token=*/false));
  EXPECT_EQ(Post("/api/release", PageHeaders())->status, 401);
  EXPECT_EQ(
      Post("/api/release", PageHeaders() + absl::StrCat("Authorization: Bearer ", kToken))->status,
      200);
  // Stopping needs no token, but still the page's secret.
  EXPECT_EQ(Post("/api/estop", PageHeaders())->status, 200);
  EXPECT_EQ(
      Post("/api/estop", {absl::StrCat("Host: ", server_->listen_address()), "X-Legd-Request: 1"})
          ->status,
      403);
  EXPECT_THAT(control_.calls(), ElementsAre("release", "estop live view"));
}

TEST_F(WebServerTest, PageCarriesAFreshSecretPerRun) {
  Start();
  auto again = HttpRequest("GET", base_ + "/index.html");
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(SecretIn(again->body), secret_);
  EXPECT_THAT(again->body, Not(HasSubstr("@LEGD_CSRF_SECRET@")));
  const std::string first = secret_;
  server_.reset();
  Start();
  EXPECT_NE(secret_, first);
}

TEST_F(WebServerTest, EveryReplyCarriesTheSecurityHeaders) {
  Start();
  const std::string host = absl::StrCat("Host: ", server_->listen_address());
  struct Case {
    const char* what;
    absl::StatusOr<HttpResponse> reply;
    long status;
  };
  const Case cases[] = {
      {"page", HttpRequest("GET", base_ + "/"), 200},
      {"script", HttpRequest("GET", base_ + "/app.js"), 200},
      {"style", HttpRequest("GET", base_ + "/style.css"), 200},
      {"unknown path", HttpRequest("GET", base_ + "/nothing"), 404},
      {"wrong method", HttpRequest("POST", base_ + "/"), 405},
      {"control without the secret", Post("/api/release", {host, "X-Legd-Request: 1"}), 403},
      {"control", Post("/api/release", PageHeaders()), 200},
      {"foreign Host", HttpRequest("GET", base_ + "/", RebindingHeaders()), 403},
      {"WebSocket without a ticket", Upgrade("/ws", {host}), 403},
      // Errors civetweb finds itself.
      {"malformed request", RawExchange(port_, "NONSENSE\r\n\r\n"), 400},
      // One civetweb on its own answers without any headers at all.
      {"WebSocket handshake without a key",
       RawExchange(port_, absl::StrCat("GET /ws HTTP/1.1\r\n", host,
                                       "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                       "Sec-WebSocket-Version: 13\r\n\r\n")),
       400},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(c.reply.ok()) << c.what << ": " << c.reply.status();
    EXPECT_EQ(c.reply->status, c.status) << c.what;
    EXPECT_THAT(c.reply->headers,
                HasSubstr("Content-Security-Policy: default-src 'self'; connect-src 'self'; "
                          "frame-ancestors 'none'"))
        << c.what;
    EXPECT_THAT(c.reply->headers, HasSubstr("X-Frame-Options: DENY")) << c.what;
    EXPECT_THAT(c.reply->headers, HasSubstr("X-Content-Type-Options: nosniff")) << c.what;
  }
}

TEST_F(WebServerTest, StreamOpensWithATicketOnce) {
  Start();
  const std::string host = absl::StrCat("Host: ", server_->listen_address());
  EXPECT_EQ(Upgrade("/ws", {host})->status, 403);
  EXPECT_EQ(Upgrade("/ws?ticket=0123456789abcdef0123456789abcdef", {host})->status, 403);
  const std::string ticket = Ticket();
  ASSERT_EQ(ticket.size(), 32u);
  auto ws = OpenStream(ticket);
  ASSERT_TRUE(ws.ok()) << ws.status();
  server_->Publish(R"({"scan": 1})");
  EXPECT_EQ((*ws)->Next(absl::Seconds(5)), R"({"scan": 1})");
  EXPECT_EQ(Upgrade("/ws?ticket=" + ticket, {host})->status, 403);
  EXPECT_FALSE(OpenStream(ticket).ok());
}

TEST_F(WebServerTest, StreamNeedsTheTokenWhenStreamsDo) {
  Start(rpc::AuthPolicy(kToken, /*streams_need_token=*/true));
  const std::string host = absl::StrCat("Host: ", server_->listen_address());
  EXPECT_EQ(Post("/api/stream-ticket", PageHeaders())->status, 401);
  EXPECT_EQ(Post("/api/stream-ticket", PageHeaders() + "Authorization: Bearer not-the-token-at-all")
                ->status,
            401);
  // The token in the URL opens nothing.
  EXPECT_EQ(Upgrade(absl::StrCat("/ws?token=", kToken), {host})->status, 403);
  EXPECT_EQ(server_->viewers(), 0u);
  const std::string ticket = Ticket(PageHeaders() + absl::StrCat("Authorization: Bearer ", kToken));
  ASSERT_FALSE(ticket.empty());
  auto ws = OpenStream(ticket);
  ASSERT_TRUE(ws.ok()) << ws.status();
  server_->Publish(R"({"scan": 2})");
  EXPECT_EQ((*ws)->Next(absl::Seconds(5)), R"({"scan": 2})");
}

TEST_F(WebServerTest, EmergencyStopAnswersWhileViewersAndSlowClientsHoldWorkers) {
  Start();
  const size_t max_viewers = WebServer::Options().max_viewers;
  std::vector<std::unique_ptr<WebSocketClient>> viewers;
  for (size_t i = 0; i < max_viewers; ++i) {
    auto ws = OpenStream(Ticket());
    ASSERT_TRUE(ws.ok()) << ws.status();
    viewers.push_back(*std::move(ws));
  }
  // One more viewer is refused before the upgrade: it cannot keep a worker.
  auto extra =
      Upgrade("/ws?ticket=" + Ticket(), {absl::StrCat("Host: ", server_->listen_address())});
  ASSERT_TRUE(extra.ok()) << extra.status();
  EXPECT_EQ(extra->status, 429);
  // Clients that each hold a worker without finishing a request: silent,
  // half a header, a body that never comes. Accepted in this order, they
  // are ahead of the e-stop in civetweb's queue.
  const std::string slow_body = absl::StrCat(
      "POST /api/estop HTTP/1.1\r\nHost: ", server_->listen_address(),
      "\r\nX-Legd-Request: 1\r\nX-Legd-Csrf: ", secret_, "\r\nContent-Length: 100\r\n\r\n{");
  std::vector<net::UniqueFd> slow;
  for (size_t i = 0; i + 1 < WebServer::kReserveWorkers; ++i) {
    auto fd = net::ConnectTcp("127.0.0.1", port_, absl::Seconds(5));
    ASSERT_TRUE(fd.ok()) << fd.status();
    const std::string start = i % 3 == 0   ? ""
                              : i % 3 == 1 ? "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                           : slow_body;
    ASSERT_EQ(send(fd->get(), start.data(), start.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(start.size()));
    slow.push_back(*std::move(fd));
  }
  const absl::Time sent = absl::Now();
  auto stop = HttpRequest("POST", base_ + "/api/estop", PageHeaders(), R"({"reason": "test"})",
                          absl::Seconds(5));
  const absl::Duration took = absl::Now() - sent;
  ASSERT_TRUE(stop.ok()) << stop.status();
  EXPECT_EQ(stop->status, 200) << stop->body;
  EXPECT_THAT(control_.calls(), Contains("estop test"));
  // A stop queued behind them would wait for one to time out (2 s).
  EXPECT_LT(took, absl::Seconds(1));
  // They were still holding their workers meanwhile.
  for (const net::UniqueFd& fd : slow) {
    char c;
    const ssize_t n = recv(fd.get(), &c, 1, MSG_DONTWAIT | MSG_PEEK);
    const int err = errno;
    EXPECT_TRUE(n < 0 && (err == EAGAIN || err == EWOULDBLOCK)) << "closed already: " << n;
  }
  // And every viewer kept its stream.
  server_->Publish(R"({"scan": 3})");
  for (const auto& v : viewers) EXPECT_EQ(v->Next(absl::Seconds(5)), R"({"scan": 3})");
}

}  // namespace
}  // namespace legd::web
