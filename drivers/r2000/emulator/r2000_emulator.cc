#include "drivers/r2000/emulator/r2000_emulator.h"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "civetweb.h"
#include "drivers/r2000/pfsdp_reply.h"

namespace legd::r2000 {
namespace {

constexpr int kMaxHandles = 3;
// Bytes a TCP handle may queue while its reader lags; past this the device
// drops whole packets, as a sensor with a full send buffer does.
constexpr size_t kMaxPendingBytes = 256 * 1024;

R2000Emulator::Reply Error(int code, const std::string& text) {
  R2000Emulator::Reply r;
  r.body = {{"error_code", code}, {"error_text", text}};
  return r;
}

R2000Emulator::Reply Ok(nlohmann::json body = nlohmann::json::object()) {
  R2000Emulator::Reply r;
  r.body = std::move(body);
  r.body["error_code"] = 0;
  r.body["error_text"] = "success";
  return r;
}

std::string UrlDecode(absl::string_view s) {
  std::string out(s.size() + 1, '\0');
  const int n = mg_url_decode(s.data(), static_cast<int>(s.size()), out.data(),
                              static_cast<int>(out.size()), /*is_form_url_encoded=*/0);
  out.resize(n < 0 ? 0 : static_cast<size_t>(n));
  return out;
}

// Arguments a command knows; anything else is error 100.
bool CheckArgs(const std::map<std::string, std::string>& args,
               std::initializer_list<const char*> known, R2000Emulator::Reply* error) {
  for (const auto& [k, v] : args) {
    bool ok = false;
    for (const char* n : known) ok |= k == n;
    if (!ok) {
      *error = Error(kPfsdpUnknownArgument, absl::StrCat("unknown argument '", k, "'"));
      return false;
    }
  }
  return true;
}

}  // namespace

absl::StatusOr<std::unique_ptr<R2000Emulator>> R2000Emulator::Start(Options options) {
  std::unique_ptr<R2000Emulator> e(new R2000Emulator(std::move(options)));
  const std::string ports = absl::StrCat(e->options_.host, ":", e->options_.http_port);
  const char* mg_options[] = {
      "listening_ports",   ports.c_str(), "num_threads", "4", "request_timeout_ms", "2000",
      "enable_keep_alive", "no",          nullptr};
  mg_callbacks callbacks{};
  e->http_ = mg_start(&callbacks, e.get(), mg_options);
  if (e->http_ == nullptr) {
    return absl::UnavailableError(absl::StrCat("r2000 emulator: cannot serve HTTP on ", ports));
  }
  mg_set_request_handler(e->http_, "/", &R2000Emulator::OnHttp, e.get());
  mg_server_port port{};
  if (mg_get_server_ports(e->http_, 1, &port) < 1 || port.port <= 0) {
    return absl::UnavailableError("r2000 emulator: HTTP server bound no port");
  }
  e->http_port_ = static_cast<uint16_t>(port.port);
  e->scan_thread_ = std::thread([p = e.get()] { p->ScanLoop(); });
  return e;
}

R2000Emulator::R2000Emulator(Options options)
    : options_(std::move(options)),
      clock_(options_.clock != nullptr ? options_.clock : &HostClock()),
      boot_time_(clock_->Monotonic()),
      scene_(options_.scene != nullptr ? options_.scene : std::make_shared<StaticScene>()),
      faults_(options_.faults),
      rng_(options_.seed) {}

R2000Emulator::~R2000Emulator() {
  if (http_ != nullptr)
    net::StopWakingListener(options_.host, http_port_, [this] { mg_stop(http_); });
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (scan_thread_.joinable()) scan_thread_.join();
}

int R2000Emulator::open_handles() const {
  legd::MutexLock l(&mu_);
  return static_cast<int>(handles_.size());
}

R2000Emulator::Stats R2000Emulator::stats() const {
  legd::MutexLock l(&mu_);
  return stats_;
}

std::vector<sockaddr_in> R2000Emulator::udp_targets() const {
  legd::MutexLock l(&mu_);
  std::vector<sockaddr_in> out;
  for (const auto& [id, h] : handles_) {
    if (!h->tcp) out.push_back(h->udp_target);
  }
  return out;
}

void R2000Emulator::SetFaults(const EmulatorFaults& faults) {
  legd::MutexLock l(&mu_);
  faults_ = faults;
}

void R2000Emulator::Reboot(absl::Duration down) {
  legd::MutexLock l(&mu_);
  handles_.clear();  // closes every socket
  down_until_ = clock_->Monotonic() + down;
}

uint64_t R2000Emulator::NtpNow() const {
  // The sensor's free-running clock: seconds since power-on, 32.32.
  return static_cast<uint64_t>(absl::ToDoubleSeconds(clock_->Monotonic() - boot_time_) *
                               4294967296.0);
}

int R2000Emulator::OnHttp(mg_connection* conn, void* self_ptr) {
  auto* self = static_cast<R2000Emulator*>(self_ptr);
  const mg_request_info* req = mg_get_request_info(conn);
  {
    legd::MutexLock l(&self->mu_);
    ++self->stats_.http_requests;
    // Rebooting or unreachable: the connection closes with no reply at all.
    if (self->clock_->Monotonic() < self->down_until_ || self->faults_.unreachable) return 1;
  }
  int status = 200;
  nlohmann::json body;
  const std::string uri = req->local_uri != nullptr ? req->local_uri : "";
  if (std::strcmp(req->request_method, "GET") != 0) {
    status = 405;
  } else if (uri.rfind("/cmd/", 0) != 0 || uri.size() == 5) {
    status = 404;
  } else {
    std::vector<std::pair<std::string, std::string>> args;
    if (req->query_string != nullptr) {
      for (absl::string_view part : absl::StrSplit(req->query_string, '&', absl::SkipEmpty())) {
        const size_t eq = part.find('=');
        args.emplace_back(UrlDecode(part.substr(0, eq)),
                          eq == absl::string_view::npos ? "" : UrlDecode(part.substr(eq + 1)));
      }
    }
    Reply r = self->HandleCommand(uri.substr(5), args);
    status = r.http_status;
    body = std::move(r.body);
  }
  const std::string text = status == 200 ? body.dump() : "";
  const char* reason = status == 200   ? "OK"
                       : status == 404 ? "Not Found"
                       : status == 405 ? "Method Not Allowed"
                                       : "Bad Request";
  mg_printf(conn,
            "HTTP/1.0 %d %s\r\nContent-Type: application/json\r\nContent-Length: %zu\r\n"
            "Connection: close\r\n\r\n",
            status, reason, text.size());
  mg_write(conn, text.data(), text.size());
  return status;
}

R2000Emulator::Reply R2000Emulator::HandleCommand(
    const std::string& command, const std::vector<std::pair<std::string, std::string>>& arg_list) {
  legd::MutexLock l(&mu_);
  std::map<std::string, std::string> args(arg_list.begin(), arg_list.end());
  Reply err;
  if (command == "get_protocol_info") {
    if (!CheckArgs(args, {}, &err)) return err;
    return Ok({{"protocol_name", "pfsdp"},
               {"version_major", 1},
               {"version_minor", faults_.v100_header ? 0 : 3},
               {"commands",
                {"get_protocol_info", "list_parameters", "get_parameter", "set_parameter",
                 "reset_parameter", "reboot_device", "request_handle_tcp", "request_handle_udp",
                 "release_handle", "start_scanoutput", "stop_scanoutput", "feed_watchdog",
                 "get_scanoutput_config", "set_scanoutput_config"}}});
  }
  if (command == "list_parameters") return Ok({{"parameters", params_.Names()}});
  if (command == "get_parameter" || command == "reset_parameter") {
    if (!CheckArgs(args, {"list"}, &err)) return err;
    const auto it = args.find("list");
    if (it == args.end()) return Error(kPfsdpArgumentMissing, "argument 'list' missing");
    const std::vector<std::string> names = absl::StrSplit(it->second, ';', absl::SkipEmpty());
    nlohmann::json reply = nlohmann::json::object();
    params_.SetDeviceValue(
        "up_time", static_cast<int64_t>(absl::ToInt64Seconds(clock_->Monotonic() - boot_time_)));
    params_.SetDeviceValue("system_time_raw", NtpNow());
    ParameterStore::Result r = params_.Get(names, &reply);
    if (r.error_code != 0) return Error(r.error_code, r.error_text);
    if (command == "reset_parameter") {
      const ParameterStore defaults;
      std::vector<std::pair<std::string, std::string>> pairs;
      nlohmann::json d;
      defaults.Get(names, &d);
      for (const auto& [k, v] : d.items())
        pairs.emplace_back(k, v.is_string() ? v.get<std::string>() : v.dump());
      r = params_.Set(pairs);
      if (r.error_code != 0) return Error(r.error_code, r.error_text);
      return Ok();
    }
    return Ok(std::move(reply));
  }
  if (command == "set_parameter") {
    const int before_freq = params_.scan_frequency_hz();
    const int before_samples = params_.samples_per_scan();
    const ParameterStore::Result r = params_.Set({args.begin(), args.end()});
    if (r.error_code != 0) return Error(r.error_code, r.error_text);
    if (params_.scan_frequency_hz() != before_freq ||
        params_.samples_per_scan() != before_samples) {
      settings_changed_scans_ = 5;  // the head spins up or down for a while
    }
    return Ok();
  }
  if (command == "reboot_device") {
    handles_.clear();
    down_until_ = clock_->Monotonic() + options_.reboot_time;
    return Ok();
  }
  if (command == "request_handle_tcp" || command == "request_handle_udp") {
    return RequestHandle(command == "request_handle_tcp", args);
  }
  if (command == "release_handle" || command == "start_scanoutput" ||
      command == "stop_scanoutput" || command == "feed_watchdog" ||
      command == "get_scanoutput_config") {
    if (!CheckArgs(args, {"handle"}, &err)) return err;
    Handle* h = FindHandle(args, &err);
    if (h == nullptr) return err;
    if (command == "release_handle") {
      handles_.erase(h->id);
      return Ok();
    }
    if (command == "start_scanoutput" ||
        (command == "feed_watchdog" && !faults_.ignore_watchdog_feeds)) {
      h->last_feed = clock_->Monotonic();
    }
    if (command == "start_scanoutput") h->running = true;
    if (command == "stop_scanoutput") h->running = false;
    if (command == "get_scanoutput_config") {
      nlohmann::json c = {{"packet_type", std::string(1, static_cast<char>(h->packet_type))},
                          {"watchdog", h->watchdog ? "on" : "off"},
                          {"watchdogtimeout", h->watchdog_timeout_ms},
                          {"start_angle", h->start_angle},
                          {"max_num_points_scan", h->max_num_points_scan},
                          {"skip_scans", h->skip_scans}};
      if (!h->tcp) {
        c["address"] = h->udp_address;
        c["port"] = h->udp_port;
      }
      return Ok(std::move(c));
    }
    return Ok();
  }
  if (command == "set_scanoutput_config") {
    Handle* h = FindHandle(args, &err);
    if (h == nullptr) return err;
    args.erase("handle");
    return ConfigureHandle(h, args);
  }
  Reply not_found;
  not_found.http_status = 404;
  return not_found;
}

R2000Emulator::Handle* R2000Emulator::FindHandle(const std::map<std::string, std::string>& args,
                                                 Reply* error) {
  const auto it = args.find("handle");
  if (it == args.end()) {
    *error = Error(kPfsdpInvalidHandle, "no handle provided");
    return nullptr;
  }
  const auto h = handles_.find(it->second);
  if (h == handles_.end()) {
    *error = Error(kPfsdpInvalidHandle, absl::StrCat("invalid handle '", it->second, "'"));
    return nullptr;
  }
  return h->second.get();
}

R2000Emulator::Reply R2000Emulator::ConfigureHandle(
    Handle* h, const std::map<std::string, std::string>& args) {
  Reply err;
  if (!CheckArgs(args,
                 {"packet_type", "watchdog", "watchdogtimeout", "start_angle",
                  "max_num_points_scan", "skip_scans", "address", "port"},
                 &err)) {
    return err;
  }
  // Validate everything first, then apply: a refused request changes nothing.
  Handle next = {};
  next.packet_type = h->packet_type;
  next.watchdog = h->watchdog;
  next.watchdog_timeout_ms = h->watchdog_timeout_ms;
  next.start_angle = h->start_angle;
  next.max_num_points_scan = h->max_num_points_scan;
  next.skip_scans = h->skip_scans;
  const auto integer = [&](const char* key, int64_t lo, int64_t hi, int64_t* out) -> bool {
    const auto it = args.find(key);
    if (it == args.end()) return true;
    const PfsdpCheck c = ParseIntegerArgument(key, it->second, lo, hi, out);
    if (c.error_code != 0) err = Error(c.error_code, c.error_text);
    return c.error_code == 0;
  };
  if (const auto it = args.find("packet_type"); it != args.end()) {
    if (it->second == "A")
      next.packet_type = PacketType::kA;
    else if (it->second == "B")
      next.packet_type = PacketType::kB;
    else if (it->second == "C")
      next.packet_type = PacketType::kC;
    else
      return Error(kPfsdpInvalidValue,
                   absl::StrCat("packet_type '", it->second, "' is not A, B or C"));
  }
  if (const auto it = args.find("watchdog"); it != args.end()) {
    if (it->second != "on" && it->second != "off") {
      return Error(kPfsdpInvalidValue,
                   absl::StrCat("watchdog '", it->second, "' is not on or off"));
    }
    next.watchdog = it->second == "on";
  }
  int64_t start_angle = next.start_angle, max_points = next.max_num_points_scan,
          skip = next.skip_scans;
  if (!integer("watchdogtimeout", 100, 3600000, &next.watchdog_timeout_ms) ||
      !integer("start_angle", -1800000, 1800000, &start_angle) ||
      !integer("max_num_points_scan", 0, 25200, &max_points) ||
      !integer("skip_scans", 0, 100, &skip)) {
    return err;
  }
  h->packet_type = next.packet_type;
  h->watchdog = next.watchdog;
  h->watchdog_timeout_ms = next.watchdog_timeout_ms;
  h->start_angle = static_cast<int32_t>(start_angle);
  h->max_num_points_scan = static_cast<int>(max_points);
  h->skip_scans = static_cast<int>(skip);
  return Ok();
}

R2000Emulator::Reply R2000Emulator::RequestHandle(bool tcp,
                                                  const std::map<std::string, std::string>& args) {
  if (handles_.size() >= kMaxHandles) {
    return Error(kPfsdpInUse, "all 3 scan output handles are in use");
  }
  auto h = std::make_unique<Handle>();
  h->tcp = tcp;
  std::map<std::string, std::string> config = args;
  int64_t port = 0;
  if (const auto it = config.find("port"); it != config.end()) {
    if (!absl::SimpleAtoi(it->second, &port) || port < 0 || port > 65535) {
      return Error(kPfsdpInvalidValue,
                   absl::StrCat("port '", it->second, "' is not a port number"));
    }
    config.erase(it);
  }
  if (!tcp) {
    const auto a = config.find("address");
    if (a == config.end() || port == 0) {
      return Error(kPfsdpArgumentMissing, "request_handle_udp needs address and port");
    }
    auto target = net::ResolveIpv4(a->second, static_cast<uint16_t>(port));
    if (!target.ok())
      return Error(kPfsdpInvalidValue, absl::StrCat("address '", a->second, "' is not IPv4"));
    // From the device's own address, as a real sensor sends: a host that
    // filters by the sensor's address must see it.
    auto fd = net::BindUdp(options_.host, 0);
    if (!fd.ok()) return Error(kPfsdpInternal, std::string(fd.status().message()));
    h->udp_fd = std::move(*fd);
    h->udp_target = *target;
    h->udp_address = a->second;
    h->udp_port = static_cast<uint16_t>(port);
    config.erase(a);
  }
  if (Reply r = ConfigureHandle(h.get(), config); r.body["error_code"] != 0) return r;
  nlohmann::json reply;
  if (tcp) {
    auto fd = net::ListenTcp(options_.host, static_cast<uint16_t>(port), 1);
    if (!fd.ok()) return Error(kPfsdpInUse, std::string(fd.status().message()));
    reply["port"] = *net::LocalPort(fd->get());
    h->listen_fd = std::move(*fd);
  }
  h->id = absl::StrCat("s", next_handle_++);
  h->last_feed = clock_->Monotonic();
  reply["handle"] = h->id;
  ++stats_.handles_opened;
  handles_[h->id] = std::move(h);
  return Ok(std::move(reply));
}

void R2000Emulator::ExpireWatchdogs(MonoTime now) {
  for (auto it = handles_.begin(); it != handles_.end();) {
    const Handle& h = *it->second;
    if (h.watchdog && now - h.last_feed > absl::Milliseconds(h.watchdog_timeout_ms)) {
      // The sensor stops output, closes the connection and drops the handle.
      ++stats_.watchdog_expiries;
      it = handles_.erase(it);
    } else {
      ++it;
    }
  }
}

void R2000Emulator::SendTcp(Handle* h, const std::string& bytes) {
  if (!h->client_fd.valid()) {
    const int fd = accept4(h->listen_fd.get(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) {
      ++stats_.packets_dropped;
      return;
    }
    h->client_fd.reset(fd);
    // A sensor streams each packet as it is measured, never held back.
    net::NoDelay(fd);
  }
  if (h->pending.size() > kMaxPendingBytes) {
    ++stats_.packets_dropped;
  } else {
    if (faults_.garbage_probability > 0 &&
        std::uniform_real_distribution<double>(0, 1)(rng_) < faults_.garbage_probability) {
      const int n = std::uniform_int_distribution<int>(1, 64)(rng_);
      for (int i = 0; i < n; ++i) h->pending.push_back(static_cast<char>(rng_() & 0xFF));
    }
    h->pending += bytes;
    CountSent(&h->pending_usable);
  }
  while (!h->pending.empty()) {
    size_t n = h->pending.size();
    if (faults_.split_writes)
      n = std::min<size_t>(n, std::uniform_int_distribution<size_t>(1, 700)(rng_));
    const ssize_t sent =
        send(h->client_fd.get(), h->pending.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (sent < 0) {
      // A socket that is full keeps the rest for the next scan: those
      // packets are not sent yet (a test ageing data from the count must
      // not see them before the host can).
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      // The client went away; a new connect may come on the same handle.
      h->client_fd.reset();
      h->pending.clear();
      h->pending_usable = 0;
      return;
    }
    h->pending.erase(0, static_cast<size_t>(sent));
  }
  stats_.usable_packets_sent += std::exchange(h->pending_usable, 0);
}

void R2000Emulator::SendUdp(Handle* h, const std::string& bytes) {
  std::uniform_real_distribution<double> u(0, 1);
  if (faults_.udp_drop_probability > 0 && u(rng_) < faults_.udp_drop_probability) {
    ++stats_.packets_dropped;
    return;
  }
  const auto send_one = [&](const std::string& d) {
    const ssize_t sent =
        sendto(h->udp_fd.get(), d.data(), d.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
               reinterpret_cast<const sockaddr*>(&h->udp_target), sizeof(h->udp_target));
    if (sent == static_cast<ssize_t>(d.size())) {
      CountSent(&stats_.usable_packets_sent);
    } else {
      ++stats_.packets_dropped;  // the host's socket would not take it
    }
  };
  if (h->held_datagram.empty() && faults_.udp_reorder_probability > 0 &&
      u(rng_) < faults_.udp_reorder_probability) {
    h->held_datagram = bytes;  // goes out after the next one
    return;
  }
  send_one(bytes);
  if (!h->held_datagram.empty()) {
    send_one(h->held_datagram);
    h->held_datagram.clear();
  }
}

void R2000Emulator::CountSent(uint64_t* usable) {
  ++stats_.packets_sent;
  if (!faults_.CorruptsData()) ++*usable;
}

void R2000Emulator::Lie(ScanPacket* p) const {
  if (faults_.header_frequency_mhz != 0)
    p->header.scan_frequency_mhz = faults_.header_frequency_mhz;
  p->header.num_points_scan =
      static_cast<uint16_t>(p->header.num_points_scan + faults_.header_points_delta);
  p->header.status_flags |= faults_.status_flags;
  // NTP 32.32 wraps like the device's own counter would.
  p->header.timestamp_raw +=
      static_cast<uint64_t>(std::llround(faults_.timestamp_offset_s * 4294967296.0));
}

void R2000Emulator::ServeScan() {
  const int samples = params_.samples_per_scan();
  std::vector<float> ranges, amplitudes;
  const uint16_t number = scan_number_++;
  scene_->Render(absl::ToDoubleSeconds(clock_->Monotonic() - boot_time_), number, samples, &ranges,
                 &amplitudes);
  if (!params_.emitter_on()) std::fill(ranges.begin(), ranges.end(), std::nanf(""));
  const uint64_t stamp = NtpNow();
  ++stats_.scans;
  uint32_t flags = 0;
  if (settings_changed_scans_ > 0) {
    --settings_changed_scans_;
    flags |= kScanDataInfo | kNewSettings | kUnstableRotation;
  }
  if (faults_.stall || faults_.unreachable) return;
  for (auto& [id, h] : handles_) {
    if (!h->running || number % (h->skip_scans + 1) != 0) continue;
    ScanOutputSettings s;
    s.packet_type = h->packet_type;
    s.header_size = faults_.v100_header ? 60 : 76;
    s.samples_per_scan = samples;
    s.scan_frequency_hz = params_.scan_frequency_hz();
    s.clockwise = params_.clockwise();
    s.start_angle = h->start_angle;
    s.max_num_points_scan = h->max_num_points_scan;
    s.status_flags = flags;
    for (ScanPacket& p : MakeScanPackets(s, number, stamp, ranges, amplitudes)) {
      Lie(&p);
      const std::string bytes = EncodeScanPacket(p);
      if (h->tcp) {
        SendTcp(h.get(), bytes);
      } else {
        SendUdp(h.get(), bytes);
      }
    }
  }
  if (options_.on_scan_sent) options_.on_scan_sent(number, clock_->Now());
}

void R2000Emulator::ScanLoop() {
  MonoTime next = RealClock::SteadyNow();
  for (;;) {
    absl::Duration period;
    {
      legd::MutexLock l(&mu_);
      if (stop_) return;
      const MonoTime now = clock_->Monotonic();
      ExpireWatchdogs(now);
      if (now >= down_until_) ServeScan();
      period = absl::Seconds(1.0 / params_.scan_frequency_hz());
      next += period;
      // Never try to catch up a backlog: a late scan is simply late.
      const MonoTime mono_now = RealClock::SteadyNow();
      if (next < mono_now) next = mono_now + period;
      mu_.AwaitUntil(absl::Condition(&stop_), next);
    }
  }
}

}  // namespace legd::r2000
