#include "drivers/r2000/r2000_driver.h"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/pfsdp_client.h"
#include "drivers/r2000/scan_assembler.h"
#include "drivers/r2000/scan_settings.h"
#include "drivers/r2000/sensor_clock.h"
#include "drivers/r2000/stream_framer.h"
#include "drivers/r2000/watchdog_feeder.h"

namespace legd::r2000 {
namespace {

constexpr absl::Duration kPoll = absl::Milliseconds(100);
constexpr absl::Duration kCleanupTimeout = absl::Milliseconds(500);
constexpr absl::Duration kStatePeriod = absl::Seconds(1);

}  // namespace

const char* PhaseName(R2000Driver::Phase phase) {
  switch (phase) {
    case R2000Driver::Phase::kStarting: return "starting";
    case R2000Driver::Phase::kStreaming: return "streaming";
    case R2000Driver::Phase::kReconnecting: return "reconnecting";
    case R2000Driver::Phase::kStopped: return "stopped";
  }
  return "?";
}

R2000Driver::R2000Driver(R2000Options options, std::unique_ptr<HttpClientInterface> http,
                         ScanCallback on_scan, StateCallback on_state)
    : options_(std::move(options)),
      http_(std::move(http)),
      on_scan_(std::move(on_scan)),
      on_state_(std::move(on_state)) {}

R2000Driver::~R2000Driver() { Stop(); }

void R2000Driver::Start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
}

void R2000Driver::Stop() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

bool R2000Driver::stopping() const {
  legd::MutexLock l(&mu_);
  return stop_;
}

R2000Driver::State R2000Driver::state() const {
  legd::MutexLock l(&mu_);
  return state_;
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
      recent_scans_.clear();
    }
  }
  Publish();
}

void R2000Driver::Run() {
  absl::Duration backoff = options_.backoff_initial;
  while (!stopping()) {
    const uint64_t scans_before = state().scans;
    {
      legd::MutexLock l(&mu_);
      ++state_.sessions;
    }
    const absl::Status s = Session();
    if (stopping()) break;
    // A session that streamed was a working device; start the back-off over.
    if (state().scans > scans_before) backoff = options_.backoff_initial;
    SetPhase(Phase::kReconnecting, s.ok() ? "session ended" : std::string(s.message()));
    legd::MutexLock l(&mu_);
    mu_.AwaitWithTimeout(absl::Condition(&stop_), backoff);
    backoff = std::min(backoff * 2, options_.backoff_max);
  }
  SetPhase(Phase::kStopped);
}

absl::Status R2000Driver::Session() {
  PfsdpClient client(http_.get(), options_.host, options_.http_port, options_.http_timeout);
  auto info = client.GetProtocolInfo();
  if (!info.ok()) return info.status();
  if (info->protocol_name != "pfsdp" || info->version_major != 1) {
    return absl::FailedPreconditionError(absl::StrCat("device at ", client.base_url(), " speaks ",
                                                      info->protocol_name, " ", info->version_major, ".",
                                                      info->version_minor, ", not pfsdp 1.x"));
  }
  const char* request =
      options_.transport == Transport::kTcp ? "request_handle_tcp" : "request_handle_udp";
  if (std::find(info->commands.begin(), info->commands.end(), request) == info->commands.end()) {
    return absl::FailedPreconditionError(absl::StrCat("device does not offer ", request));
  }
  auto params = client.GetParameters({"vendor", "product", "serial", "revision_fw", "sampling_rate_max"});
  if (!params.ok()) return params.status();
  {
    legd::MutexLock l(&mu_);
    state_.device = absl::StrCat((*params)["vendor"], " ", (*params)["product"], " serial ",
                                 (*params)["serial"], " fw ", (*params)["revision_fw"], ", pfsdp ",
                                 info->version_major, ".", info->version_minor);
  }
  int rate_max = 0;
  if (!absl::SimpleAtoi((*params)["sampling_rate_max"], &rate_max)) rate_max = 252000;
  if (auto s = CheckScanSettings(options_.scan_frequency_hz, options_.samples_per_scan, rate_max); !s.ok()) {
    return absl::FailedPreconditionError(absl::StrCat("this sensor cannot scan so: ", s.message()));
  }
  if (auto s = client.SetParameters({{"scan_frequency", absl::StrCat(options_.scan_frequency_hz)},
                                     {"samples_per_scan", absl::StrCat(options_.samples_per_scan)}});
      !s.ok()) {
    return s;
  }

  PfsdpClient::HandleOptions ho;
  ho.packet_type = options_.packet_type;
  ho.watchdog_timeout_ms = options_.watchdog_timeout_ms;
  net::UniqueFd data;
  absl::StatusOr<PfsdpClient::Handle> handle;
  if (options_.transport == Transport::kTcp) {
    handle = client.RequestHandleTcp(ho);
  } else {
    auto local = net::LocalAddressTowards(options_.host);
    if (!local.ok()) return local.status();
    auto fd = net::BindUdp(*local, 0);
    if (!fd.ok()) return fd.status();
    auto port = net::LocalPort(fd->get());
    if (!port.ok()) return port.status();
    data = std::move(*fd);
    handle = client.RequestHandleUdp(ho, *local, *port);
  }
  if (!handle.ok()) return handle.status();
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
  } release{&cleanup, handle->id};

  if (options_.transport == Transport::kTcp) {
    auto fd = net::ConnectTcp(options_.host, handle->port, options_.http_timeout);
    if (!fd.ok()) return fd.status();
    data = std::move(*fd);
  }
  if (auto s = client.StartScanOutput(handle->id); !s.ok()) return s;
  WatchdogFeeder feeder(std::max(absl::Milliseconds(options_.watchdog_timeout_ms) / 3, absl::Milliseconds(100)),
                        [&client, id = handle->id] { return client.FeedWatchdog(id); });

  StreamFramer framer;
  ScanAssembler assembler({options_.scan_frequency_hz, options_.samples_per_scan}, options_.publish_incomplete);
  SensorClock clock;
  std::vector<uint8_t> buf(64 * 1024), packet;
  absl::Time last_scan = absl::Now();
  absl::Time last_state = absl::InfinitePast();
  bool streaming = false;
  uint64_t session_scans = 0;
  // Counters are cumulative over sessions; this session's parts add on.
  const State before = state();
  const uint64_t lost_before = before.lost_packets, incomplete_before = before.incomplete_scans,
                 resyncs_before = before.resyncs;
  double decode_s = 0;  // of the scan being assembled
  while (!stopping()) {
    if (absl::Status s = feeder.first_error(); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("watchdog feed failed: ", s.message()));
    }
    auto readable = net::WaitReadable(data.get(), kPoll);
    if (!readable.ok()) return readable.status();
    const absl::Time now = absl::Now();
    if (*readable) {
      const ssize_t n = recv(data.get(), buf.data(), buf.size(), 0);
      if (n == 0) return absl::UnavailableError("the sensor closed the data connection");
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        return absl::UnavailableError(absl::StrCat("reading scan data: ", std::strerror(errno)));
      }
      auto decode_start = std::chrono::steady_clock::now();
      framer.Append(absl::MakeConstSpan(buf.data(), static_cast<size_t>(n)));
      while (framer.Next(&packet)) {
        std::optional<perception::LaserScan> scan;
        {
          legd::MutexLock l(&mu_);
          ++state_.packets;
          auto p = ParseScanPacket(packet);
          if (!p.ok()) {
            ++state_.invalid_packets;
            continue;
          }
          clock.Observe(p->header.timestamp_s(), now);
          scan = assembler.Add(*p);
          state_.lost_packets = lost_before + assembler.lost_packets();
          state_.incomplete_scans = incomplete_before + assembler.incomplete_scans();
          state_.resyncs = resyncs_before + framer.resyncs();
          if (!scan) continue;
          ++state_.scans;
          recent_scans_.push_back(now);
          while (recent_scans_.size() > 2 && now - recent_scans_.front() > absl::Seconds(2)) {
            recent_scans_.pop_front();
          }
          if (recent_scans_.size() >= 2) {
            state_.scan_rate_hz = (recent_scans_.size() - 1) /
                                  absl::ToDoubleSeconds(recent_scans_.back() - recent_scans_.front());
          }
        }
        scan->acquisition_time =
            clock.ToHost(absl::ToDoubleSeconds(scan->acquisition_time - absl::UnixEpoch()), now);
        last_scan = now;
        ++session_scans;
        const auto decoded = std::chrono::steady_clock::now();
        decode_s += std::chrono::duration<double>(decoded - decode_start).count();
        on_scan_(std::move(*scan), decode_s);
        decode_s = 0;
        decode_start = std::chrono::steady_clock::now();
      }
      decode_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - decode_start).count();
    }
    if (now - last_scan > options_.data_timeout) {
      return absl::DeadlineExceededError(absl::StrCat("no complete scan for ",
                                                      absl::FormatDuration(now - last_scan),
                                                      " (stream stalled or cable pulled)"));
    }
    if (!streaming && session_scans > 0) {
      streaming = true;
      SetPhase(Phase::kStreaming);
      last_state = now;
    } else if (now - last_state > kStatePeriod) {
      last_state = now;
      Publish();
    }
  }
  return absl::OkStatus();
}

}  // namespace legd::r2000
