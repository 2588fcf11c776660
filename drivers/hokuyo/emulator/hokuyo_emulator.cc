#include "drivers/hokuyo/emulator/hokuyo_emulator.h"

#include <poll.h>
#include <sys/socket.h>

#include <cerrno>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/hokuyo/emulator/scan_reply_renderer.h"
#include "drivers/hokuyo/scip_codec.h"

namespace legd::hokuyo {
namespace {

// The loop's tick: scans go out within this of their time.
constexpr int kTickMs = 2;
// Bytes queued for a client that does not read; past this a sensor with a
// full send buffer drops what it would send.
constexpr size_t kMaxQueued = 1 << 20;

}  // namespace

SensorParameters ModelParameters(HokuyoModel model) {
  SensorParameters p;  // ARES 1440, AMIN 0, AMAX 1080, AFRT 540, SCAN 2400 for both (§C9)
  if (model == HokuyoModel::kUtm30lxEw) {
    p.model = "UTM-30LX-EW";
    p.dmin_mm = 23;
    p.dmax_mm = 60000;
  } else {
    p.model = "UST-10LX";
    p.dmin_mm = 20;
    p.dmax_mm = 30000;
  }
  return p;
}

absl::StatusOr<std::unique_ptr<HokuyoEmulator>> HokuyoEmulator::Start(Options options) {
  std::unique_ptr<HokuyoEmulator> e(new HokuyoEmulator(std::move(options)));
  ASSIGN_OR_RETURN(auto fd, net::ListenTcp(e->options_.host, e->options_.port));
  ASSIGN_OR_RETURN(auto port, net::LocalPort(fd.get()));
  e->listen_fd_ = std::move(fd);
  e->port_ = port;
  e->thread_ = std::thread([p = e.get()] { p->Loop(); });
  return e;
}

HokuyoEmulator::HokuyoEmulator(Options options)
    : options_(std::move(options)),
      params_(ModelParameters(options_.model)),
      boot_(clock_.Monotonic()),
      scene_(options_.scene != nullptr ? options_.scene : std::make_shared<r2000::StaticScene>()),
      faults_(options_.faults),
      clock_zero_(boot_),
      down_until_(boot_),
      rng_(options_.seed) {}

HokuyoEmulator::~HokuyoEmulator() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

HokuyoEmulator::Stats HokuyoEmulator::stats() const {
  legd::MutexLock l(&mu_);
  return stats_;
}

bool HokuyoEmulator::streaming() const {
  legd::MutexLock l(&mu_);
  return stream_ != nullptr;
}

void HokuyoEmulator::SetFaults(const HokuyoFaults& faults) {
  legd::MutexLock l(&mu_);
  faults_ = faults;
}

void HokuyoEmulator::Reboot(absl::Duration down) {
  legd::MutexLock l(&mu_);
  client_.reset();
  stream_.reset();
  laser_on_ = false;
  time_adjust_ = false;
  ResetClock();
  down_until_ = clock_.Monotonic() + down;
}

void HokuyoEmulator::CloseConnection() {
  legd::MutexLock l(&mu_);
  client_.reset();
}

std::string HokuyoEmulator::HandleCommand(const std::string& line) {
  legd::MutexLock l(&mu_);
  return Handle(line);
}

uint32_t HokuyoEmulator::SensorMs() const {
  const int64_t ms = absl::ToInt64Milliseconds(clock_.Monotonic() - clock_zero_);
  return static_cast<uint32_t>((static_cast<int64_t>(faults_.timestamp_offset_ms) + ms) & 0xFFFFFF);
}

void HokuyoEmulator::ResetClock() {
  clock_zero_ = clock_.Monotonic();
  ++stats_.resets;
}

void HokuyoEmulator::Loop() {
  for (;;) {
    int client = -1;
    {
      legd::MutexLock l(&mu_);
      if (stop_) return;
      client = client_.get();
    }
    pollfd fds[2] = {{listen_fd_.get(), POLLIN, 0}, {client, POLLIN, 0}};
    (void)poll(fds, client >= 0 ? 2 : 1, kTickMs);
    legd::MutexLock l(&mu_);
    Accept();
    ReadCommands();
    const MonoTime now = clock_.Monotonic();
    if (stream_ != nullptr && now >= stream_->next) ServeScan(now);
    Flush();
  }
}

void HokuyoEmulator::Accept() {
  const int fd = accept4(listen_fd_.get(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return;
  net::NoDelay(fd);  // a reply goes out whole, never held for an ACK
  if (clock_.Monotonic() < down_until_) {
    net::UniqueFd refused(fd);  // rebooting: the connection closes at once
    ++stats_.refused_connections;
    return;
  }
  // One client at a time; the newer one wins, as a sensor whose old peer
  // vanished without a FIN must let the reconnecting host in.
  client_.reset(fd);
  in_.clear();
  out_.clear();
  ++stats_.connections;
}

void HokuyoEmulator::ReadCommands() {
  char buf[4096];
  while (client_.valid()) {
    const ssize_t n = recv(client_.get(), buf, sizeof(buf), MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      client_.reset();
      return;
    }
    if (n < 0) break;
    in_.append(buf, static_cast<size_t>(n));
  }
  // A command ends with LF, CR or CR LF (§C1); the empty line between CR
  // and LF is no command.
  for (size_t end; (end = in_.find_first_of("\r\n")) != std::string::npos;) {
    const std::string line = in_.substr(0, end);
    in_.erase(0, end + 1);
    if (line.empty()) continue;
    ++stats_.commands;
    Queue(Handle(line));
  }
  if (in_.size() > 4096) in_.clear();  // no line end in sight: not SCIP
}

std::string HokuyoEmulator::Reply(const std::string& echo, const std::string& status,
                                  std::vector<std::string> lines) const {
  return EncodeScipReply({echo, status, std::move(lines)});
}

std::string HokuyoEmulator::Handle(const std::string& line) {
  const std::string code = line.substr(0, line.find(';'));
  if (time_adjust_ && code != "TM0" && code != "TM1" && code != "TM2" && code != "VV" &&
      code != "II") {
    return Reply(line, "0E");  // only QT's 0E is sourced (§C2); the rest is a choice (✘)
  }
  const auto idle = [&] {
    stream_.reset();
    laser_on_ = false;
  };
  if (code == "QT") {
    idle();
    return Reply(line, "00");
  }
  if (code == "RS" || code == "RT") {
    idle();
    ResetClock();
    return Reply(line, "00");
  }
  if (code == "BM") {
    if (laser_on_) return Reply(line, "02");
    laser_on_ = true;
    return Reply(line, "00");
  }
  if (code == "VV") {
    return Reply(line, "00",
                 {"VEND:Hokuyo Automatic Co., Ltd.;", absl::StrCat("PROD:", params_.model, ";"),
                  "FIRM:legd hokuyo-emulator;", "PROT:SCIP 2.2;", "SERI:EMU0000001;"});
  }
  if (code == "PP") {
    const SensorParameters& p = params_;
    return Reply(line, "00",
                 {absl::StrCat("MODL:", p.model, ";"), absl::StrCat("DMIN:", p.dmin_mm, ";"),
                  absl::StrCat("DMAX:", p.dmax_mm, ";"), absl::StrCat("ARES:", p.ares, ";"),
                  absl::StrCat("AMIN:", p.amin, ";"), absl::StrCat("AMAX:", p.amax, ";"),
                  absl::StrCat("AFRT:", p.afrt, ";"), absl::StrCat("SCAN:", p.scan_rpm, ";")});
  }
  if (code == "II") {
    // The UST's texts and TIME's format are not known (§C3 ✘).
    return Reply(line, "00",
                 {absl::StrCat("MODL:", params_.model, ";"),
                  absl::StrCat("LASR:", laser_on_ ? "ON" : "OFF", ";"),
                  absl::StrCat("SCSP:", params_.scan_rpm, ";"), "MESM:Measuring by Normal Mode;",
                  "SBPS:Ethernet 100 [Mbps];", absl::StrCat("TIME:", SensorMs(), ";"),
                  "STAT:Stable 000 no error.;"});
  }
  if (code == "TM0") {
    if (time_adjust_) return Reply(line, "02");
    idle();
    time_adjust_ = true;
    return Reply(line, "00");
  }
  if (code == "TM1") {
    if (!time_adjust_) return Reply(line, "04");
    return Reply(line, "00", {EncodeScipValue(SensorMs(), 4)});
  }
  if (code == "TM2") {
    if (!time_adjust_) return Reply(line, "03");
    time_adjust_ = false;
    return Reply(line, "00");
  }
  if (code.size() >= 2 && (code.compare(0, 2, "MD") == 0 || code.compare(0, 2, "ME") == 0))
    return StartScans(line);
  return Reply(line, "0E");  // undefined command (SCIP 2.0 table, §C2)
}

std::string HokuyoEmulator::StartScans(const std::string& line) {
  std::string status;
  auto parsed = ParseScanCommand(line, &status);
  if (!parsed.ok()) return Reply(line, status);
  const ScanCommand& c = parsed->command;
  if (c.start_step < params_.amin || c.end_step > params_.amax) return Reply(line, "04");
  // A new MD replaces the one running (urg_library's note, §C4 ◐).
  stream_ = std::make_unique<Stream>();
  stream_->command = c;
  stream_->tag = parsed->tag;
  stream_->remaining = c.scans;
  stream_->next = clock_.Monotonic() + absl::Seconds(params_.scan_period_s());
  laser_on_ = true;
  return Reply(line, "00");
}

void HokuyoEmulator::ServeScan(MonoTime now) {
  Stream& s = *stream_;
  const absl::Duration period = absl::Seconds(params_.scan_period_s() * (s.command.interval + 1));
  s.next += period;
  if (s.next < now) s.next = now + period;  // fell behind (a slow machine): no burst
  const RenderedScan r = RenderScan(scene_.get(), absl::ToDoubleSeconds(now - boot_),
                                    scan_number_++, params_, s.command);
  std::uniform_real_distribution<double> u(0, 1);
  std::string status = "99";
  if (faults_.error_status_probability > 0 && u(rng_) < faults_.error_status_probability) {
    status = faults_.error_status;
    ++stats_.error_statuses;
  }
  // The echo counts down N−1 … 0 for a finite MD, and shows 00 for an
  // endless one (§C4 ◐).
  const int shown = s.command.scans == 0 ? 0 : s.remaining - 1;
  std::string block = EncodeScipReply(
      MakeScanReply(s.command, s.tag, shown, SensorMs(), r.distance_mm, r.intensity, status));
  if (status == "99" && faults_.bad_checksum_probability > 0 &&
      u(rng_) < faults_.bad_checksum_probability) {
    // The last data line's sum sits before the final "\n\n".
    char& sum = block[block.size() - 3];
    sum = static_cast<char>(kMinScipChar + (sum - kMinScipChar + 1) % 64);
    ++stats_.bad_checksums;
  }
  ++stats_.scans_sent;
  Queue(block);
  if (s.command.scans != 0 && --s.remaining <= 0) {
    stream_.reset();
    laser_on_ = false;  // SCIP 2.0: the laser goes off after N scans (§C4; the UST's behaviour ✘)
  }
}

void HokuyoEmulator::Queue(const std::string& block) {
  if (faults_.stall || !client_.valid()) return;
  if (out_.size() > kMaxQueued) return;
  if (faults_.garbage_probability > 0 &&
      std::uniform_real_distribution<double>(0, 1)(rng_) < faults_.garbage_probability) {
    ++stats_.garbage;
    const int n = std::uniform_int_distribution<int>(1, 40)(rng_);
    if (rng_() % 2 == 0) {
      // Binary junk glued to the next echo. No line feeds: those would cut
      // the reply itself, which no resync can mend.
      for (int i = 0; i < n; ++i) {
        char c = static_cast<char>(rng_() & 0xFF);
        out_.push_back(c == '\n' ? '\x01' : c);
      }
    } else {
      // A junk block of its own, as §C10's emulator sends.
      for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>('A' + rng_() % 26));
      out_ += "\n\n";
    }
  }
  out_ += block;
}

void HokuyoEmulator::Flush() {
  if (!client_.valid()) {
    out_.clear();
    return;
  }
  while (!out_.empty()) {
    size_t n = out_.size();
    if (faults_.split_writes)
      n = std::min<size_t>(n, std::uniform_int_distribution<size_t>(1, 40)(rng_));
    const ssize_t sent = send(client_.get(), out_.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
      client_.reset();
      out_.clear();
      return;
    }
    out_.erase(0, static_cast<size_t>(sent));
  }
}

}  // namespace legd::hokuyo
