#pragma once

#include <deque>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "base/clock.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "server/recording/channel_feeds.h"
#include "server/rpc/auth_policy.h"
#include "server/web/host_allow_list.h"

struct mg_context;
struct mg_connection;

namespace legd::foxglove_ws {

// The Foxglove WebSocket live connection (docs/foxglove.md): Foxglove,
// Lichtblick or any foxglove.websocket.v1 client sees the robot live, on
// the recording's channels (recording::RecordingChannels), served by
// civetweb on a listener of its own.
//
// Nothing runs while no client is connected. With clients, the daemon's
// frames come through recording::ChannelFeeds, are converted once on one
// encoder thread, and go to each client that subscribed to their channel
// into slots of its own: the newest frame per channel wins (a few for
// /tf and /legd/status, which carry several kinds), so a slow client
// misses frames (counted) and never slows the pipeline or the others.
// Each client has its own sender thread.
//
// Who may connect, as for the live view and the streams: the Host header
// must name legd (web::HostAllowList: DNS rebinding), a web page only from
// an allowed origin, the token when the streams need one (the
// Authorization header, or ?token= for browsers, which cannot set
// headers), and with TLS configured a token only from loopback
// (web::CheckPlaintextExposure).
class FoxgloveServer {
 public:
  struct Options {
    std::string address = "127.0.0.1:8765";  // host:port, port 0 picks one
    std::vector<std::string> allowed_hosts;  // server.web_allowed_hosts
    // Besides https://app.foxglove.dev (server.foxglove_allowed_origins).
    std::vector<std::string> allowed_origins;
    size_t max_clients = 4;
    // LiDARs publishing (their frames share the scan-driven channels).
    size_t lidars = 1;
    bool tls_configured = false;
    std::string name = "legd";
    // Frames waiting for the encoder; more are dropped and counted.
    size_t queue_bytes = 8 << 20;
  };
  // civetweb workers beyond one per client: refused handshakes and plain
  // requests get one while every client slot is held.
  static constexpr size_t kReserveWorkers = 4;

  // `feeds` (whose jobs the encoder runs), `auth`, `clock`, `metrics`
  // outlive this. UNAVAILABLE naming the address when it cannot listen.
  static absl::StatusOr<std::unique_ptr<FoxgloveServer>> Start(const Options& options,
                                                               recording::ChannelFeeds* feeds,
                                                               const rpc::AuthPolicy* auth,
                                                               const Clock* clock,
                                                               metrics::Registry* metrics);
  ~FoxgloveServer();  // unsubscribes, closes every client, stops civetweb

  const std::string& listen_address() const { return listen_address_; }
  size_t clients() const;

 private:
  struct Client;
  class Fanout;
  FoxgloveServer(Options options, recording::ChannelFeeds* feeds, const rpc::AuthPolicy* auth,
                 const Clock* clock, metrics::Registry* metrics);

  static int OnBeginRequest(mg_connection* conn);
  static int OnWsConnect(const mg_connection* conn, void* self);
  static void OnWsReady(mg_connection* conn, void* self);
  static int OnWsData(mg_connection* conn, int bits, char* data, size_t len, void* self);
  static void OnWsClose(const mg_connection* conn, void* self);
  absl::Status Admit(const mg_connection* conn) const;
  void SendLoop(std::shared_ptr<Client> c);
  void EncodeLoop();
  void Enqueue(size_t bytes, recording::MessageJob job);
  // The feeds run while any client is connected.
  void UpdateFeeds();

  const Options options_;
  recording::ChannelFeeds* feeds_;
  const rpc::AuthPolicy* auth_;
  const Clock* clock_;
  const std::vector<recording::ChannelSpec> channels_;
  const std::string server_info_;
  const std::string advertise_;
  web::HostAllowList hosts_;
  mg_context* ctx_ = nullptr;
  std::string host_;
  uint16_t port_ = 0;
  std::string listen_address_;

  mutable legd::Mutex mu_;  // the clients
  std::vector<std::shared_ptr<Client>> clients_ ABSL_GUARDED_BY(mu_);
  // The newest state of each component, for a client that subscribes to
  // /legd/status after it changed.
  std::map<std::string, std::shared_ptr<const std::string>> components_ ABSL_GUARDED_BY(mu_);

  legd::Mutex feeds_mu_;  // UpdateFeeds
  bool feeding_ ABSL_GUARDED_BY(feeds_mu_) = false;
  bool closing_ ABSL_GUARDED_BY(feeds_mu_) = false;

  legd::Mutex queue_mu_;
  std::deque<std::pair<size_t, recording::MessageJob>> queue_ ABSL_GUARDED_BY(queue_mu_);
  size_t queued_bytes_ ABSL_GUARDED_BY(queue_mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(queue_mu_) = false;
  std::thread encoder_;

  metrics::Gauge* clients_gauge_;
  metrics::Counter* sent_;
  metrics::Counter* dropped_;
};

}  // namespace legd::foxglove_ws
