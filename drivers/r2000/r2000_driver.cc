#include "drivers/r2000/r2000_driver.h"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/realtime_priority.h"
#include "base/status_macros.h"
#include "drivers/net/read_dating.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/pfsdp_client.h"
#include "drivers/r2000/scan_settings.h"

namespace legd::r2000 {
namespace {

constexpr absl::Duration kPoll = absl::Milliseconds(100);
constexpr int kReaderPriority = 30;  // SCHED_FIFO, where the process may
constexpr absl::Duration kCleanupTimeout = absl::Milliseconds(500);
constexpr absl::Duration kStatePeriod = absl::Seconds(1);

struct UdpChannel {
  net::UniqueFd fd;
  sockaddr_in peer{};         // the sensor's address
  std::string local_address;  // where the sensor is told to send
  uint16_t port = 0;
};

// A UDP socket for the sensor's datagrams, connected to the sensor's
// address before the sensor is told its port, so that from its first
// datagram on the kernel takes no one else's.
absl::StatusOr<UdpChannel> OpenUdp(const std::string& host) {
  UdpChannel c;
  ASSIGN_OR_RETURN(auto local, net::LocalAddressTowards(host));
  ASSIGN_OR_RETURN(auto fd, net::BindUdp(local, 0));
  // Before the sensor is told to send: the host turns stamping on a moment
  // after the first socket asks.
  net::StampReceives(fd.get());
  ASSIGN_OR_RETURN(auto peer, net::ConnectUdp(fd.get(), host));
  ASSIGN_OR_RETURN(auto port, net::LocalPort(fd.get()));
  c.fd = std::move(fd);
  c.peer = peer;
  c.local_address = local;
  c.port = port;
  return c;
}

// One read of the data socket, stamped with the clock as it returned.
struct Read {
  ssize_t bytes = 0;
  int error = 0;         // errno when bytes < 0
  bool foreign = false;  // a datagram from another address than the sensor's
  MonoTime arrival;
  absl::Time wall;
  std::optional<absl::Time> kernel_stamp;  // when the host received the newest bytes
};

Read ReadOnce(int fd, const std::optional<sockaddr_in>& udp_peer, const Clock& clock,
              const SteadyWallTime& wall, std::vector<uint8_t>* buf) {
  Read r;
  sockaddr_in from{};
  const net::Received got =
      net::ReceiveStamped(fd, buf->data(), buf->size(), udp_peer ? &from : nullptr);
  r.bytes = got.bytes;
  r.error = got.error;
  r.kernel_stamp = got.kernel_stamp;
  // The clock is read before anything is done with the bytes: a scan's age
  // counts from here, and decoding must not make it look younger.
  r.arrival = clock.Monotonic();
  r.wall = wall.At(r.arrival);
  // Connected, the socket takes only the sensor's datagrams. One from
  // elsewhere was queued before the connect, or the filter is not in
  // place; either way it is counted, so that it shows.
  r.foreign = udp_peer && r.bytes >= 0 && from.sin_addr.s_addr != udp_peer->sin_addr.s_addr;
  // The sensor may hold a scan's last segment back until this side ACKs
  // (Nagle against delayed ACKs: scans 25-50 ms late on loopback).
  if (!udp_peer && r.bytes > 0) net::QuickAck(fd);
  return r;
}

}  // namespace

const char* PhaseName(R2000Driver::Phase phase) {
  switch (phase) {
    case R2000Driver::Phase::kStarting:
      return "starting";
    case R2000Driver::Phase::kStreaming:
      return "streaming";
    case R2000Driver::Phase::kReconnecting:
      return "reconnecting";
    case R2000Driver::Phase::kStopped:
      return "stopped";
  }
  return "?";
}

R2000Driver::R2000Driver(R2000Options options, const Clock* clock,
                         std::unique_ptr<HttpClientInterface> http, ScanCallback on_scan,
                         StateCallback on_state)
    : options_(std::move(options)),
      settings_{options_.scan_frequency_hz, options_.samples_per_scan},
      clock_(clock),
      wall_(*clock),
      http_(std::move(http)),
      on_scan_(std::move(on_scan)),
      on_state_(std::move(on_state)),
      loop_(options_.backoff_initial, options_.backoff_max) {}

R2000Driver::~R2000Driver() { Stop(); }

void R2000Driver::Start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
}

void R2000Driver::Stop() {
  loop_.RequestStop();
  if (thread_.joinable()) thread_.join();
}

bool R2000Driver::stopping() const { return loop_.stopping(); }

R2000Driver::State R2000Driver::state() const {
  State s;
  {
    legd::MutexLock l(&mu_);
    s = state_;
  }
  s.sessions = loop_.sessions();
  return s;
}

void R2000Driver::Publish() {
  if (on_state_) on_state_(state());
}

void R2000Driver::SetPhase(Phase phase, const std::string& error) {
  {
    legd::MutexLock l(&mu_);
    state_.phase = phase;
    if (!error.empty()) state_.last_error = error;
    if (phase != Phase::kStreaming) {
      state_.scan_rate_hz = 0;
      rate_.Clear();
    }
  }
  Publish();
}

void R2000Driver::Run() {
  // Scans age from their arrival: a reader that waits for a core behind
  // ordinary threads makes them look younger than they are. Below the
  // motion loop (40), above everything ordinary, where allowed.
  (void)RaiseThreadToRealtime(kReaderPriority);
  loop_.Run([this] { return Session(); }, [this] { return state().scans; },
            [this](const absl::Status& s) {
              SetPhase(Phase::kReconnecting, s.ok() ? "session ended" : std::string(s.message()));
            });
  SetPhase(Phase::kStopped);
}

absl::Status R2000Driver::Configure(PfsdpClient* client) {
  ASSIGN_OR_RETURN(auto info, client->GetProtocolInfo());
  if (info.protocol_name != "pfsdp" || info.version_major != 1) {
    return absl::FailedPreconditionError(absl::StrCat("device at ", client->base_url(), " speaks ",
                                                      info.protocol_name, " ", info.version_major,
                                                      ".", info.version_minor, ", not pfsdp 1.x"));
  }
  const char* request =
      options_.transport == Transport::kTcp ? "request_handle_tcp" : "request_handle_udp";
  if (std::find(info.commands.begin(), info.commands.end(), request) == info.commands.end()) {
    return absl::FailedPreconditionError(absl::StrCat("device does not offer ", request));
  }
  ASSIGN_OR_RETURN(auto params, client->GetParameters({"vendor", "product", "serial", "revision_fw",
                                                       "sampling_rate_max"}));
  {
    legd::MutexLock l(&mu_);
    state_.device = absl::StrCat(params["vendor"], " ", params["product"], " serial ",
                                 params["serial"], " fw ", params["revision_fw"], ", pfsdp ",
                                 info.version_major, ".", info.version_minor);
  }
  int rate_max = 0;
  if (!absl::SimpleAtoi(params["sampling_rate_max"], &rate_max)) rate_max = 252000;
  if (auto s = CheckScanSettings(settings_.scan_frequency_hz, settings_.samples_per_scan, rate_max);
      !s.ok()) {
    return absl::FailedPreconditionError(absl::StrCat("this sensor cannot scan so: ", s.message()));
  }
  return client->SetParameters({{"scan_frequency", absl::StrCat(settings_.scan_frequency_hz)},
                                {"samples_per_scan", absl::StrCat(settings_.samples_per_scan)}});
}

absl::StatusOr<R2000Driver::DataChannel> R2000Driver::RequestHandle(PfsdpClient* client) {
  PfsdpClient::HandleOptions ho;
  ho.packet_type = options_.packet_type;
  ho.watchdog_timeout_ms = options_.watchdog_timeout_ms;
  DataChannel channel;
  absl::StatusOr<PfsdpClient::Handle> handle;
  if (options_.transport == Transport::kTcp) {
    handle = client->RequestHandleTcp(ho);
  } else {
    ASSIGN_OR_RETURN(auto udp, OpenUdp(options_.host));
    channel.fd = std::move(udp.fd);
    channel.udp_peer = udp.peer;
    handle = client->RequestHandleUdp(ho, udp.local_address, udp.port);
  }
  if (!handle.ok()) return handle.status();
  channel.handle = *handle;
  return channel;
}

absl::Status R2000Driver::ConnectTcp(DataChannel* channel) {
  if (options_.transport != Transport::kTcp) return absl::OkStatus();
  ASSIGN_OR_RETURN(auto fd,
                   net::ConnectTcp(options_.host, channel->handle.port, options_.http_timeout));
  net::StampReceives(fd.get());  // before the sensor is told to send, as for UDP
  channel->fd = std::move(fd);
  return absl::OkStatus();
}

// The session's steps: handshake and settings (Configure), a handle and its
// data socket (RequestHandle, ConnectTcp), the output started, the watchdog
// fed from a timer, then the stream until it ends (Stream).
absl::Status R2000Driver::Session() {
  PfsdpClient client(http_.get(), options_.host, options_.http_port, options_.http_timeout);
  RETURN_IF_ERROR(Configure(&client));
  ASSIGN_OR_RETURN(DataChannel channel, RequestHandle(&client));
  // From here on the handle is released on every path, or the sensor's
  // three slots fill with zombies.
  PfsdpClient cleanup(http_.get(), options_.host, options_.http_port, kCleanupTimeout);
  struct Release {
    PfsdpClient* c;
    std::string id;
    ~Release() {
      (void)c->StopScanOutput(id);
      (void)c->ReleaseHandle(id);
    }
  } release{&cleanup, channel.handle.id};
  RETURN_IF_ERROR(ConnectTcp(&channel));
  // No scan data comes before the sensor is told to send it: what waits
  // in the socket when the stream starts arrived after this.
  const MonoTime requested = clock_->Monotonic();
  RETURN_IF_ERROR(client.StartScanOutput(channel.handle.id));
  WatchdogFeeder feeder(
      std::max(absl::Milliseconds(options_.watchdog_timeout_ms) / 3, absl::Milliseconds(100)),
      [&client, id = channel.handle.id] { return client.FeedWatchdog(id); }, clock_);
  return Stream(channel, feeder, requested);
}

void R2000Driver::Account(const State& before, const ScanStream& stream, uint64_t foreign) {
  legd::MutexLock l(&mu_);
  state_.stream = before.stream + stream.counters();
  state_.foreign_datagrams = before.foreign_datagrams + foreign;
  if (!stream.last_mismatch().empty()) state_.last_mismatch = stream.last_mismatch();
  if (const std::string flagged = stream.last_flagged(); !flagged.empty())
    state_.last_flagged = flagged;
  state_.warnings = stream.warnings();
}

void R2000Driver::CountScan(MonoTime arrival) {
  legd::MutexLock l(&mu_);
  ++state_.scans;
  rate_.Add(arrival);
  state_.scan_rate_hz = rate_.hz();
}

// What one session's stream keeps between reads.
struct R2000Driver::StreamState {
  StreamState(const NegotiatedSettings& settings, bool publish_incomplete, const Clock& clock,
              MonoTime requested, State before_session)
      : stream(settings, publish_incomplete),
        buf(64 * 1024),
        last_scan(clock.Monotonic()),
        last_state(last_scan),
        before(std::move(before_session)),
        dating(clock, requested) {}
  ScanStream stream;
  std::vector<uint8_t> buf;
  MonoTime last_scan;   // when the latest scan was completed
  MonoTime last_state;  // when the state was last published
  bool streaming = false;
  uint64_t session_scans = 0, foreign = 0;
  // Counters are cumulative over sessions; this session's parts add on.
  const State before;
  absl::Duration decode;  // spent on the scan being assembled
  net::ReadDating dating;
};

absl::Status R2000Driver::Stream(const DataChannel& channel, const WatchdogFeeder& feeder,
                                 MonoTime requested) {
  StreamState st(settings_, options_.publish_incomplete, *clock_, requested, state());
  while (!stopping()) {
    if (absl::Status s = feeder.first_error(); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("watchdog feed failed: ", s.message()));
    }
    ASSIGN_OR_RETURN(auto readable, st.dating.AwaitReadable(channel.fd.get(), kPoll));
    MonoTime now = clock_->Monotonic();
    if (readable) {
      ASSIGN_OR_RETURN(now, ReadAndDecode(channel, &st));
    }
    RETURN_IF_ERROR(CheckStall(now, st));
    ReportProgress(now, &st);
  }
  return absl::OkStatus();
}

absl::StatusOr<MonoTime> R2000Driver::ReadAndDecode(const DataChannel& channel, StreamState* st) {
  const int fd = channel.fd.get();
  Read r = ReadOnce(fd, channel.udp_peer, *clock_, wall_, &st->buf);
  const MonoTime now = r.arrival;
  // Dated no later than its bytes arrived, never by when this thread got
  // round to them after running the pipeline.
  r.arrival = st->dating.Dated(fd, r.arrival, r.kernel_stamp);
  if (r.bytes == 0 && !channel.udp_peer) {
    return absl::UnavailableError("the sensor closed the data connection");
  }
  if (r.bytes < 0) {
    // Nothing read: the stall check still runs, so a socket that keeps
    // waking with nothing to read cannot hold a stalled session open.
    if (r.error == EINTR || r.error == EAGAIN) return now;
    return absl::UnavailableError(absl::StrCat("reading scan data: ", std::strerror(r.error)));
  }
  if (r.foreign) {
    ++st->foreign;
  } else {
    // The decode stage's cost, on the same clock: from the bytes (or the
    // previous scan's hand-off) to each scan completed.
    MonoTime decode_start = clock_->Monotonic();
    st->stream.Add(absl::MakeConstSpan(st->buf.data(), static_cast<size_t>(r.bytes)), r.wall,
                   [&](LaserScan scan) {
                     Account(st->before, st->stream, st->foreign);
                     CountScan(r.arrival);
                     st->last_scan = r.arrival;
                     ++st->session_scans;
                     st->decode += clock_->Monotonic() - decode_start;
                     on_scan_(std::move(scan), r.arrival, absl::ToDoubleSeconds(st->decode));
                     st->decode = absl::ZeroDuration();
                     decode_start = clock_->Monotonic();
                   });
    st->decode += clock_->Monotonic() - decode_start;
  }
  Account(st->before, st->stream, st->foreign);
  return now;
}

absl::Status R2000Driver::CheckStall(MonoTime now, const StreamState& st) const {
  if (now - st.last_scan <= options_.data_timeout) return absl::OkStatus();
  return absl::DeadlineExceededError(absl::StrCat("no complete scan for ",
                                                  absl::FormatDuration(now - st.last_scan),
                                                  " (stream stalled or cable pulled)"));
}

void R2000Driver::ReportProgress(MonoTime now, StreamState* st) {
  if (!st->streaming && st->session_scans > 0) {
    st->streaming = true;
    SetPhase(Phase::kStreaming);
    st->last_state = now;
  } else if (now - st->last_state > kStatePeriod) {
    st->last_state = now;
    Publish();
  }
}

}  // namespace legd::r2000
