#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/host_port.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "server/rpc/auth_policy.h"
#include "server/rpc/following_commands.h"
#include "server/rpc/following_control_interface.h"
#include "server/web/frame_encoder.h"
#include "server/web/host_allow_list.h"
#include "server/web/stream_tickets.h"

struct mg_context;
struct mg_connection;

namespace legd::web {

// The live view (docs/live-view.md), served by legd with civetweb: the page
// and its script (compiled in), a WebSocket that pushes one JSON frame per
// scan, and the controls (lock, release, follow, e-stop) through the same
// authorization as the RPCs. Each browser has its own sender thread and a
// latest-wins slot, like a gRPC stream: a slow browser misses frames
// (counted) and never slows the pipeline or the other browsers.
//
// It takes orders only from its own page: every request must name legd in
// its Host header (host_allow_list.h), every /api/ request must carry the
// page's secret, and the stream opens with a single-use ticket
// (stream_tickets.h); docs/live-view.md, Security.
class WebServer {
 public:
  struct Options {
    std::string address = "127.0.0.1:8080";  // host:port, port 0 picks one
    // Names the view answers to besides localhost, IP literals and
    // `address` (server.web_allowed_hosts).
    std::vector<std::string> allowed_hosts;
    size_t max_viewers = 8;
    double max_rate_hz = 20;  // per browser; ?max_rate_hz= asks for less
    // The API is served over TLS: controls and tokens from loopback only
    // (plaintext_guard.h).
    bool tls_configured = false;
  };
  // civetweb workers beyond one per viewer, which no WebSocket can take:
  // they keep /api/estop answered while every viewer slot is held and a
  // few clients sit on connections without finishing a request (Start).
  static constexpr size_t kReserveWorkers = 16;
  static absl::StatusOr<std::unique_ptr<WebServer>> Start(const Options& options,
                                                          const rpc::AuthPolicy* auth,
                                                          rpc::FollowingControlInterface* control,
                                                          const Clock* clock,
                                                          metrics::Registry* metrics);
  ~WebServer();  // closes every viewer, then stops civetweb

  const std::string& listen_address() const { return listen_address_; }
  // Whether a frame published now would reach anyone (build it only then):
  // a viewer is connected and the last ViewFrame was handed over at least
  // most of a period of max_rate_hz ago.
  bool WantsFrame() const;
  // Hands one frame to the encoder, which prints it as JSON once, off the
  // caller's thread, and puts it in every viewer's slot.
  void Publish(v1::ViewFrame frame);
  // Puts one JSON frame in every viewer's slot.
  void Publish(std::string json);
  size_t viewers() const;

 private:
  struct Viewer;
  WebServer(Options options, const rpc::AuthPolicy* auth, rpc::FollowingControlInterface* control,
            const Clock* clock, metrics::Registry* metrics);

  // The Host allow-list, the CSRF secret and the page carrying it.
  absl::Status PreparePage(const HostPort& address);
  static int OnBeginRequest(mg_connection* conn);
  static int OnHttpError(mg_connection* conn, int status, const char* message);
  static int OnPage(mg_connection* conn, void* self);
  static int OnApi(mg_connection* conn, void* self);
  static int OnWsConnect(const mg_connection* conn, void* self);
  static void OnWsReady(mg_connection* conn, void* self);
  static int OnWsData(mg_connection* conn, int bits, char* data, size_t len, void* self);
  static void OnWsClose(const mg_connection* conn, void* self);
  void SendLoop(std::shared_ptr<Viewer> v);
  // A frame the encoder replaced before printing it: every viewer missed it.
  void CountMissedByAll();
  // The /api/ guards: from the page (its headers, origin and secret), then
  // the RPCs' authorization for `access`.
  absl::Status CheckFromPage(const mg_connection* conn) const;
  absl::Status Authorize(const mg_connection* conn, rpc::Access access,
                         const std::optional<absl::string_view>& authorization) const;
  void IssueTicket(mg_connection* conn);

  const Options options_;
  const rpc::AuthPolicy* auth_;
  rpc::FollowingControlInterface* control_;
  rpc::FollowingCommands commands_;
  const Clock* clock_;
  mg_context* ctx_ = nullptr;
  std::string host_;
  uint16_t port_ = 0;
  std::string listen_address_;
  HostAllowList hosts_;
  // One secret per run, in every copy of the page (Start says why).
  std::string csrf_secret_;
  std::string page_;  // index.html with the secret in it
  StreamTickets tickets_;

  mutable legd::Mutex mu_;
  std::vector<std::shared_ptr<Viewer>> viewers_ ABSL_GUARDED_BY(mu_);
  absl::Time last_frame_ ABSL_GUARDED_BY(mu_) = absl::InfinitePast();
  metrics::Gauge* viewers_gauge_;
  metrics::Counter* sent_;
  metrics::Counter* dropped_;
  // Before civetweb stops (~WebServer): its sink writes to the viewers.
  std::unique_ptr<FrameEncoder> encoder_;
};

}  // namespace legd::web
