#include "server/foxglove/foxglove_server.h"

#include <algorithm>
#include <cstring>
#include <map>

#include "absl/strings/str_cat.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "civetweb.h"
#include "drivers/net/socket.h"
#include "legd/v1/daemon.pb.h"
#include "server/common/secure_random.h"
#include "server/foxglove/foxglove_protocol.h"
#include "server/recording/mcap_recorder.h"
#include "server/web/civet_request.h"
#include "server/web/plaintext_guard.h"

namespace legd::foxglove_ws {
namespace {

using recording::Channel;

// Foxglove's web app; Lichtblick and other pages are added by config.
constexpr char kFoxgloveAppOrigin[] = "https://app.foxglove.dev";

// Text messages (status replies) queued for a client that does not take
// them: beyond this it is not reading, and is closed.
constexpr size_t kMaxQueuedText = 64;

// How many of a channel's newest messages a client keeps before the
// oldest is dropped: one frame per channel and LiDAR (latest wins; the
// LiDARs share the scan-driven channels), two transforms per LiDAR on /tf
// (laser -> base and base -> odom each scan), and a burst of state changes
// on /legd/status.
size_t Depth(size_t channel, size_t lidars) {
  switch (channel) {
    case Channel::kScans:
    case Channel::kLegClusters:
    case Channel::kFoxgloveScan:
    case Channel::kClusterScene:
      return lidars;
    case Channel::kTransforms:
      return 2 * lidars;
    case Channel::kStatus:
      return 64;
    default:
      return 1;
  }
}

// A message waiting for one client.
struct Pending {
  uint32_t subscription = 0;
  uint64_t time_ns = 0;
  std::shared_ptr<const std::string> payload;
};

}  // namespace

struct FoxgloveServer::Client {
  Client(const mg_connection* c, size_t channels, size_t lidars)
      : conn(c), lidars(lidars), session(channels) {}
  const mg_connection* conn;
  const size_t lidars;
  legd::Mutex mu;
  ClientSession session ABSL_GUARDED_BY(mu);
  std::map<size_t, std::deque<Pending>> pending ABSL_GUARDED_BY(mu);
  std::deque<std::string> text ABSL_GUARDED_BY(mu);  // JSON to send first
  bool closed ABSL_GUARDED_BY(mu) = false;
  // A write failed (the client stopped reading for the write timeout):
  // nothing more is sent, and its next message closes it.
  bool broken ABSL_GUARDED_BY(mu) = false;
  bool ready = false;   // under the server's mu_
  std::mutex write_mu;  // held while writing to conn; closing waits for it
  std::thread thread;

  bool HasWork() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu) {
    return closed || !text.empty() || !pending.empty();
  }

  // Queues a message of `channel` if the client subscribed to it; false
  // when an older one made way for it.
  bool Offer(size_t channel, uint64_t time_ns, const std::shared_ptr<const std::string>& payload) {
    legd::MutexLock l(&mu);
    const auto sub = session.SubscriptionOf(channel);
    if (!sub || closed) return true;
    return Push(channel, {*sub, time_ns, payload});
  }

  bool Push(size_t channel, Pending p) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu) {
    std::deque<Pending>& q = pending[channel];
    const bool full = q.size() >= Depth(channel, lidars);
    if (full) q.pop_front();
    q.push_back(std::move(p));
    return !full;
  }
};

// The encoder's sink: each message once, then to every client subscribed
// to its channel.
class FoxgloveServer::Fanout final : public recording::MessageSink {
 public:
  explicit Fanout(FoxgloveServer* server) : server_(server) {}
  void Write(size_t channel, uint64_t log_time_ns, uint64_t /*publish_time_ns*/,
             std::string_view data) override {
    auto payload = std::make_shared<const std::string>(data);
    std::vector<std::shared_ptr<Client>> clients;
    {
      legd::MutexLock l(&server_->mu_);
      if (channel == Channel::kStatus) {
        v1::ComponentStatus status;
        if (status.ParseFromString(*payload)) server_->components_[status.name()] = payload;
      }
      clients = server_->clients_;
    }
    for (const auto& c : clients) {
      if (!c->Offer(channel, log_time_ns, payload)) server_->dropped_->Increment();
    }
  }

 private:
  FoxgloveServer* server_;
};

FoxgloveServer::FoxgloveServer(Options options, recording::ChannelFeeds* feeds,
                               const rpc::AuthPolicy* auth, const Clock* clock,
                               metrics::Registry* m)
    : options_(std::move(options)),
      feeds_(feeds),
      auth_(auth),
      clock_(clock),
      channels_(recording::RecordingChannels(/*foxglove=*/true)),
      server_info_(ServerInfoJson(options_.name, common::SecureRandomHex(8).value_or(absl::StrCat(
                                                     absl::ToUnixNanos(clock->Now()))))),
      advertise_(AdvertiseJson(channels_)),
      clients_gauge_(
          m->NewGaugeFamily("legd_foxglove_clients", "Foxglove WebSocket clients connected")
              ->Add({})),
      sent_(m->NewCounterFamily("legd_foxglove_messages_sent_total",
                                "Messages sent to Foxglove clients")
                ->Add({})),
      dropped_(m->NewCounterFamily(
                    "legd_foxglove_messages_dropped_total",
                    "Messages a Foxglove client missed: a newer one took its place, or the "
                    "encoder's queue was full")
                   ->Add({})) {}

absl::StatusOr<std::unique_ptr<FoxgloveServer>> FoxgloveServer::Start(
    const Options& options, recording::ChannelFeeds* feeds, const rpc::AuthPolicy* auth,
    const Clock* clock, metrics::Registry* metrics) {
  auto hp = ParseHostPort(options.address);
  if (!hp.ok())
    return absl::InvalidArgumentError(
        absl::StrCat("server.foxglove_address: ", hp.status().message()));
  std::unique_ptr<FoxgloveServer> f(new FoxgloveServer(options, feeds, auth, clock, metrics));
  f->host_ = hp->host;
  ASSIGN_OR_RETURN(auto list, web::HostAllowList::ForListener(options.allowed_hosts, *hp));
  f->hosts_ = std::move(list);
  f->encoder_ = std::thread([self = f.get()] { self->EncodeLoop(); });

  const std::string ports = absl::StrCat(hp->host, ":", hp->port);
  const std::string threads = absl::StrCat(options.max_clients + kReserveWorkers);
  // Writes to a client that stopped reading give up after 2 s (the sender
  // alone waits); pings find a vanished client.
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
  callbacks.begin_request = &FoxgloveServer::OnBeginRequest;
  callbacks.http_error = &web::ReplyHttpError;
  f->ctx_ = mg_start(&callbacks, f.get(), mg_options);
  if (f->ctx_ == nullptr) {
    return absl::UnavailableError(absl::StrCat("cannot serve the Foxglove connection on ",
                                               options.address,
                                               ": address in use or not available"));
  }
  static const char* kProtocols[] = {kSubprotocol};
  static mg_websocket_subprotocols kSubprotocols = {1, kProtocols};
  mg_set_websocket_handler_with_subprotocols(
      f->ctx_, "/", &kSubprotocols, &FoxgloveServer::OnWsConnect, &FoxgloveServer::OnWsReady,
      &FoxgloveServer::OnWsData, &FoxgloveServer::OnWsClose, f.get());
  mg_server_port port{};
  if (mg_get_server_ports(f->ctx_, 1, &port) < 1 || port.port <= 0) {
    return absl::UnavailableError("Foxglove connection: civetweb bound no port");
  }
  f->port_ = static_cast<uint16_t>(port.port);
  f->listen_address_ = FormatHostPort(hp->host, f->port_);
  return f;
}

FoxgloveServer::~FoxgloveServer() {
  {
    legd::MutexLock l(&feeds_mu_);
    closing_ = true;
    feeding_ = false;
    feeds_->Unsubscribe();
  }
  // civetweb closes every WebSocket (OnWsClose ends its sender) and is
  // woken from its poll by a connection.
  if (ctx_ != nullptr) net::StopWakingListener(host_, port_, [this] { mg_stop(ctx_); });
  {
    legd::MutexLock l(&queue_mu_);
    stopping_ = true;
  }
  if (encoder_.joinable()) encoder_.join();
}

size_t FoxgloveServer::clients() const {
  legd::MutexLock l(&mu_);
  return clients_.size();
}

int FoxgloveServer::OnBeginRequest(mg_connection* conn) {
  // Plain HTTP (a browser opening the address): say what this port is.
  const char* upgrade = mg_get_header(conn, "Upgrade");
  if (upgrade != nullptr) return 0;
  web::Reply(
      conn, 426, "Upgrade Required", "text/plain; charset=utf-8",
      "legd's Foxglove WebSocket (foxglove.websocket.v1): open it in Foxglove or Lichtblick as "
      "ws://HOST:PORT (docs/foxglove.md)\n");
  return 426;
}

absl::Status FoxgloveServer::Admit(const mg_connection* conn) const {
  const mg_request_info* ri = mg_get_request_info(conn);
  if (!hosts_.Allows(mg_get_header(conn, "Host"))) {
    return absl::PermissionDeniedError(
        "Host header names another server (add the name to server.web_allowed_hosts)");
  }
  if (const char* origin = mg_get_header(conn, "Origin"); !web::SameOrigin(conn)) {
    bool allowed = std::string(origin) == kFoxgloveAppOrigin;
    for (const std::string& o : options_.allowed_origins) allowed = allowed || o == origin;
    if (!allowed) {
      return absl::PermissionDeniedError(
          absl::StrCat("a web page from ", origin,
                       " may not open the Foxglove connection (add it to "
                       "server.foxglove_allowed_origins)"));
    }
  }
  if (ri->acceptedWebSocketSubprotocol == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("offer the WebSocket subprotocol ", kSubprotocol));
  }
  std::optional<std::string> bearer;
  if (auto h = web::Authorization(conn)) bearer = std::string(*h);
  if (const std::string token = web::QueryParam(ri, "token"); !token.empty())
    bearer = absl::StrCat("Bearer ", token);
  const std::string peer = web::PeerOf(ri);
  RETURN_IF_ERROR(web::CheckPlaintextExposure(options_.tls_configured, rpc::Access::kRead, peer,
                                              bearer.has_value()));
  return auth_->Check(
      rpc::Access::kRead, peer,
      bearer ? std::optional<absl::string_view>(*bearer) : std::optional<absl::string_view>());
}

int FoxgloveServer::OnWsConnect(const mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<FoxgloveServer*>(self_ptr);
  if (absl::Status s = self->Admit(conn); !s.ok()) return web::RefuseUpgrade(conn, s);
  if (!web::HandshakeKeyFits(conn))
    return web::RefuseUpgrade(conn, absl::InvalidArgumentError("bad Sec-WebSocket-Key"));
  {
    legd::MutexLock l(&self->mu_);
    // A connection civetweb reuses may have left an entry that never became
    // ready (a handshake civetweb dropped after this said yes).
    self->clients_.erase(
        std::remove_if(self->clients_.begin(), self->clients_.end(),
                       [conn](const auto& c) { return c->conn == conn && !c->ready; }),
        self->clients_.end());
    if (self->clients_.size() < self->options_.max_clients) {
      self->clients_.push_back(
          std::make_shared<Client>(conn, self->channels_.size(), self->options_.lidars));
      self->clients_gauge_->Set(static_cast<double>(self->clients_.size()));
      return 0;
    }
  }
  return web::RefuseUpgrade(
      conn, absl::ResourceExhaustedError(
                absl::StrCat("all ", self->options_.max_clients,
                             " Foxglove client slots are taken (server.foxglove_max_clients)")));
}

void FoxgloveServer::OnWsReady(mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<FoxgloveServer*>(self_ptr);
  {
    legd::MutexLock l(&self->mu_);
    for (const auto& c : self->clients_) {
      if (c->conn != conn || c->ready) continue;
      c->ready = true;
      {
        legd::MutexLock cl(&c->mu);
        c->text.push_back(self->server_info_);
        c->text.push_back(self->advertise_);
      }
      c->thread = std::thread([self, c] { self->SendLoop(c); });
    }
  }
  self->UpdateFeeds();
}

int FoxgloveServer::OnWsData(mg_connection* conn, int bits, char* data, size_t len,
                             void* self_ptr) {
  auto* self = static_cast<FoxgloveServer*>(self_ptr);
  const int opcode = bits & 0x0f;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (opcode != MG_WEBSOCKET_OPCODE_TEXT && opcode != MG_WEBSOCKET_OPCODE_BINARY) return 1;
  // The server's lock, then the client's (as OnWsReady), so the states of
  // the components cannot change between the copy and the subscription.
  legd::MutexLock l(&self->mu_);
  std::shared_ptr<Client> c;
  for (const auto& x : self->clients_) {
    if (x->conn == conn) c = x;
  }
  if (c == nullptr) return 0;
  legd::MutexLock cl(&c->mu);
  if (c->broken || c->text.size() >= kMaxQueuedText) return 0;  // not reading: close it
  if (opcode == MG_WEBSOCKET_OPCODE_BINARY) {
    c->text.push_back(c->session.HandleBinary());
    return 1;
  }
  const bool had_status = c->session.Subscribed(Channel::kStatus);
  for (std::string& reply : c->session.HandleText(std::string_view(data, len)))
    c->text.push_back(std::move(reply));
  // A new subscriber to the states gets each component's as it is now.
  if (const auto sub = c->session.SubscriptionOf(Channel::kStatus); sub && !had_status) {
    const uint64_t now = recording::LogTimeNs(self->clock_->Now());
    for (const auto& [name, status] : self->components_)
      c->Push(Channel::kStatus, {*sub, now, status});
  }
  return 1;
}

void FoxgloveServer::OnWsClose(const mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<FoxgloveServer*>(self_ptr);
  std::shared_ptr<Client> c;
  {
    legd::MutexLock l(&self->mu_);
    for (auto it = self->clients_.begin(); it != self->clients_.end(); ++it) {
      if ((*it)->conn == conn) {
        c = *it;
        self->clients_.erase(it);
        break;
      }
    }
    self->clients_gauge_->Set(static_cast<double>(self->clients_.size()));
  }
  if (c == nullptr) return;
  {
    legd::MutexLock l(&c->mu);
    c->closed = true;
  }
  // Wait out a write in progress; after this the sender never touches conn.
  { std::lock_guard<std::mutex> w(c->write_mu); }
  if (c->thread.joinable()) c->thread.join();
  self->UpdateFeeds();
}

void FoxgloveServer::UpdateFeeds() {
  legd::MutexLock l(&feeds_mu_);
  if (closing_) return;
  const bool want = clients() > 0;
  if (want == feeding_) return;
  feeding_ = want;
  if (!want) {
    feeds_->Unsubscribe();
    return;
  }
  // The daemon may be stopping: then nothing more comes.
  feeds_
      ->Subscribe(
          /*foxglove=*/true,
          [this](size_t bytes, recording::MessageJob job) { Enqueue(bytes, std::move(job)); })
      .IgnoreError();
}

void FoxgloveServer::Enqueue(size_t bytes, recording::MessageJob job) {
  legd::MutexLock l(&queue_mu_);
  if (stopping_ || queued_bytes_ + bytes > options_.queue_bytes) {
    dropped_->Increment();
    return;
  }
  queued_bytes_ += bytes;
  queue_.emplace_back(bytes, std::move(job));
}

void FoxgloveServer::EncodeLoop() {
  Fanout fanout(this);
  for (;;) {
    std::pair<size_t, recording::MessageJob> next;
    {
      legd::MutexLock l(&queue_mu_);
      queue_mu_.Await(absl::Condition(
          +[](FoxgloveServer* s) ABSL_EXCLUSIVE_LOCKS_REQUIRED(s->queue_mu_) {
            return s->stopping_ || !s->queue_.empty();
          },
          this));
      if (stopping_) return;
      next = std::move(queue_.front());
      queue_.pop_front();
      queued_bytes_ -= next.first;
    }
    next.second(fanout);
  }
}

void FoxgloveServer::SendLoop(std::shared_ptr<Client> c) {
  for (;;) {
    std::deque<std::string> text;
    std::map<size_t, std::deque<Pending>> pending;
    {
      legd::MutexLock l(&c->mu);
      c->mu.Await(absl::Condition(c.get(), &Client::HasWork));
      if (c->closed) return;
      text.swap(c->text);
      pending.swap(c->pending);
    }
    std::lock_guard<std::mutex> w(c->write_mu);
    {
      legd::MutexLock l(&c->mu);
      if (c->closed) return;
    }
    auto* conn = const_cast<mg_connection*>(c->conn);
    const auto broken = [&c] {
      legd::MutexLock l(&c->mu);
      c->broken = true;
    };
    for (const std::string& t : text) {
      if (mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, t.data(), t.size()) <= 0)
        return broken();
    }
    for (const auto& [channel, messages] : pending) {
      for (const Pending& p : messages) {
        const std::string frame = MessageDataFrame(p.subscription, p.time_ns, *p.payload);
        if (mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_BINARY, frame.data(), frame.size()) <= 0)
          return broken();
        sent_->Increment();
      }
    }
  }
}

}  // namespace legd::foxglove_ws
