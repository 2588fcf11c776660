#include "drivers/sick/emulator/sick_emulator.h"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "base/clock.h"
#include "base/status_macros.h"
#include "drivers/sick/cola_reader.h"
#include "drivers/sick/cola_telegram.h"
#include "drivers/sick/cola_writer.h"
#include "drivers/sick/sopas_commands.h"

namespace legd::sick {
namespace {

// Bytes a connection may queue while its reader lags; past this whole
// scans are dropped, as a device with a full send buffer does.
constexpr size_t kMaxPendingBytes = 512 * 1024;
constexpr absl::Duration kIdlePoll = absl::Milliseconds(20);

// The scene's beam nearest to SICK angle `angle` (1/10000 degree): the
// scene's beams are `samples` over 360° from -180°, robot frame, and SICK's
// 90° is the robot's 0°.
int SceneBeam(int64_t angle, int samples) {
  const double robot_deg = angle / 10000.0 - 90.0;
  const long i = std::lround((robot_deg + 180.0) / 360.0 * samples);
  return static_cast<int>(((i % samples) + samples) % samples);
}

}  // namespace

absl::StatusOr<std::unique_ptr<SickEmulator>> SickEmulator::Start(Options options) {
  ASSIGN_OR_RETURN(auto listen, net::ListenTcp(options.host, options.port));
  ASSIGN_OR_RETURN(auto port, net::LocalPort(listen.get()));
  std::unique_ptr<SickEmulator> e(new SickEmulator(std::move(options), std::move(listen), port));
  e->thread_ = std::thread([p = e.get()] { p->Loop(); });
  return e;
}

SickEmulator::SickEmulator(Options options, net::UniqueFd listen, uint16_t port)
    : options_(std::move(options)),
      listen_(std::move(listen)),
      port_(port),
      scene_(options_.scene != nullptr ? options_.scene : std::make_shared<r2000::StaticScene>()),
      faults_(options_.faults),
      clock_(options_.clock != nullptr ? options_.clock : &HostClock()),
      boot_time_(clock_->Monotonic()),
      rng_(options_.seed) {}

SickEmulator::~SickEmulator() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

SickEmulator::Stats SickEmulator::stats() const {
  legd::MutexLock l(&mu_);
  Stats s = stats_;
  s.open_connections = static_cast<int>(clients_.size());
  s.streaming_connections = 0;
  for (const auto& c : clients_) s.streaming_connections += c->streaming ? 1 : 0;
  return s;
}

void SickEmulator::SetFaults(const SickEmulatorFaults& faults) {
  legd::MutexLock l(&mu_);
  faults_ = faults;
}

void SickEmulator::Reboot(absl::Duration down) {
  legd::MutexLock l(&mu_);
  clients_.clear();  // closes every connection
  down_until_ = clock_->Monotonic() + down;
  boot_time_ = down_until_;
  scan_counter_ = 0;
  measuring_ = true;
}

uint32_t SickEmulator::ScanMicros(const SickModel& m) {
  // From the first point to the last: the points at the measurement
  // frequency (in 1/100 Hz).
  return static_cast<uint32_t>(m.points * 1e4 / m.measurement_frequency);
}

bool SickEmulator::Chance(double p) {
  return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p;
}

uint32_t SickEmulator::DeviceMicros() const {
  // µs since power-on, wrapping at 2^32 as the device's counter does.
  const int64_t us =
      absl::ToInt64Microseconds(clock_->Monotonic() - boot_time_) + faults_.timestamp_offset_us;
  return static_cast<uint32_t>(static_cast<uint64_t>(us));
}

LmdScanData SickEmulator::RenderScan(uint16_t telegram_counter, uint32_t now_us) {
  // The emulator's thread renders under the same lock (the counters and
  // the faults are its).
  legd::MutexLock l(&mu_);
  return RenderScanLocked(telegram_counter, now_us);
}

LmdScanData SickEmulator::RenderScanLocked(uint16_t telegram_counter, uint32_t now_us) {
  const SickModel& m = options_.model;
  LmdScanData d;
  d.version = 1;
  d.device_number = 1;
  d.serial_number = m.serial_number;
  d.device_status[1] = faults_.device_error ? 1 : 0;
  d.telegram_counter = telegram_counter;
  d.scan_counter = scan_counter_;
  // Stamped at the scan's first point (the LMS reading of §D6), sent now.
  const uint32_t scan_us = ScanMicros(m);
  d.time_since_startup_us = now_us - scan_us;
  d.time_of_transmission_us = now_us;
  d.output_status[0] = 1;
  d.scan_frequency = m.scan_frequency;
  d.measurement_frequency = m.measurement_frequency;
  const int samples = std::max(1, static_cast<int>(std::lround(3600000.0 / m.angular_step)));
  std::vector<float> ranges, amplitudes;
  scene_->Render(absl::ToDoubleSeconds(clock_->Monotonic() - boot_time_), scan_counter_, samples,
                 &ranges, &amplitudes);
  LmdChannel dist{"DIST1", 1.0f, 0.0f, m.start_angle, m.angular_step, {}};
  LmdChannel rssi{"RSSI1", 1.0f, 0.0f, m.start_angle, m.angular_step, {}};
  for (int i = 0; i < m.points; ++i) {
    const int beam = SceneBeam(m.start_angle + static_cast<int64_t>(i) * m.angular_step, samples);
    const float r = beam < static_cast<int>(ranges.size()) ? ranges[beam] : std::nanf("");
    // No echo (or beyond the device's range): 0, as the devices send it.
    const bool echo = std::isfinite(r) && r > 0 && r < m.range_max_m;
    dist.data.push_back(
        echo ? static_cast<uint16_t>(std::clamp(std::lround(r * 1000.0), 1L, 65535L)) : 0);
    const float a = beam < static_cast<int>(amplitudes.size()) ? amplitudes[beam] : 0.0f;
    rssi.data.push_back(static_cast<uint16_t>(
        std::clamp(m.rssi_16bit ? a * 16.0f : a / 16.0f, 0.0f, m.rssi_16bit ? 65535.0f : 255.0f)));
  }
  d.channels16.push_back(std::move(dist));
  (m.rssi_16bit ? d.channels16 : d.channels8).push_back(std::move(rssi));
  return d;
}

void SickEmulator::Loop() {
  MonoTime next_scan = RealClock::SteadyNow();
  for (;;) {
    std::vector<pollfd> fds;
    absl::Duration wait;
    {
      legd::MutexLock l(&mu_);
      if (stop_) return;
      const MonoTime now = RealClock::SteadyNow();
      if (now >= next_scan) {
        const absl::Duration period = absl::Seconds(100.0 / options_.model.scan_frequency);
        // Its first scan measured since power-on (a reboot boots when it is
        // up again, so this also waits out the reboot): a scan is stamped
        // at its first point, so one sent sooner would be stamped before
        // power-on (the device counter wrapping to just under 2^32).
        const absl::Duration scan_time = absl::Microseconds(ScanMicros(options_.model));
        if (clock_->Monotonic() >= boot_time_ + scan_time) ServeScan();
        next_scan += period;
        // Never catch up a backlog: a late scan is simply late.
        if (next_scan < now) next_scan = now + period;
      }
      wait = std::min(next_scan - now, kIdlePoll);
      fds.push_back({listen_.get(), POLLIN, 0});
      for (const auto& c : clients_) {
        fds.push_back(
            {c->fd.get(), static_cast<short>(POLLIN | (c->pending.empty() ? 0 : POLLOUT)), 0});
      }
    }
    // Waits without the lock; what became ready is found by trying every
    // socket without blocking (a Reboot may have closed some meanwhile).
    (void)poll(fds.data(), fds.size(),
               static_cast<int>(std::max<int64_t>(0, absl::ToInt64Milliseconds(wait))));
    legd::MutexLock l(&mu_);
    AcceptAll();
    for (auto it = clients_.begin(); it != clients_.end();) {
      if (Serve(it->get())) {
        Flush(it->get());
        ++it;
      } else {
        it = clients_.erase(it);
      }
    }
  }
}

void SickEmulator::AcceptAll() {
  for (;;) {
    const int fd = accept4(listen_.get(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return;
    net::UniqueFd owned(fd);
    if (clock_->Monotonic() < down_until_) continue;  // rebooting: closed at once
    net::NoDelay(fd);  // a telegram goes out whole, never held for an ACK
    auto c = std::make_unique<Client>();
    c->fd = std::move(owned);
    c->framer = std::make_unique<ColaFramer>(options_.dialect);
    ++stats_.connections;
    clients_.push_back(std::move(c));
  }
}

bool SickEmulator::Serve(Client* c) {
  char buf[4096];
  for (;;) {
    const ssize_t n = recv(c->fd.get(), buf, sizeof(buf), MSG_DONTWAIT);
    if (n == 0) return false;
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
      return false;
    }
    c->framer->Append(
        absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(buf), static_cast<size_t>(n)));
  }
  std::string request;
  while (c->framer->Next(&request)) {
    ++stats_.requests;
    if (faults_.stall) continue;  // heard, never answered
    Send(c, FrameTelegram(options_.dialect, Answer(c, request)));
  }
  return true;
}

std::string SickEmulator::Error(uint16_t code) {
  ++stats_.errors;
  return ErrorAnswer(options_.dialect, code);
}

std::string SickEmulator::Answer(Client* c, const std::string& request) {
  const Dialect d = options_.dialect;
  const SickModel& m = options_.model;
  auto t = ParseTelegram(d, request);
  if (!t.ok()) return Error(0x0C);  // UNKNOWN_COLA_COMMAND (✘ choice)
  const std::string answer_type = AnswerType(t->type);
  ColaWriter w(d, answer_type, t->name);
  ColaReader args(d, t->params);
  if (t->type == "sMN") {
    if (t->name == "SetAccessMode") {
      const uint8_t level = args.U8("level");
      const uint32_t hash = args.U32("password");
      c->logged_in = args.ok() && !faults_.refuse_login && PasswordHashFor(level) != 0 &&
                     hash == PasswordHashFor(level);
      return w.U8(c->logged_in ? 1 : 0).payload();
    }
    if (t->name == "LMCstartmeas" || t->name == "LMCstopmeas") {
      if (options_.require_login && !c->logged_in) return Error(0x01);  // METHODIN_ACCESSDENIED
      measuring_ = t->name == "LMCstartmeas";
      return w.U8(0).payload();
    }
    if (t->name == "Run") {
      c->logged_in = false;  // Run leaves the configuration level (§D5)
      return w.U8(1).payload();
    }
    if (t->name == "mEEwriteall") return w.U8(1).payload();
    return Error(0x02);  // METHODIN_UNKNOWNINDEX (✘)
  }
  if (t->type == "sRN") {
    if (t->name == "DeviceIdent") return w.String(m.device_type).String(m.version).payload();
    if (t->name == "SerialNumber") return w.String(absl::StrCat(m.serial_number)).payload();
    if (t->name == "FirmwareVersion") return w.String(m.version).payload();
    if (t->name == "SCdevicestate") {
      return w.U8(faults_.device_error ? kDeviceStateError : kDeviceStateReady).payload();
    }
    if (t->name == "LMPscancfg") {
      const int32_t stop = m.start_angle + (m.points - 1) * m.angular_step;
      return w.U32(m.scan_frequency)
          .U16(1)
          .U32(m.angular_step)
          .I32(m.start_angle)
          .I32(stop)
          .payload();
    }
    if (t->name == "LMDscandata") {
      LmdScanData scan = RenderScanLocked(c->telegram_counter++, DeviceMicros());
      scan.polled = true;
      return EncodeLmdScanData(d, scan);
    }
    return Error(0x03);  // VARIABLE_UNKNOWNINDEX (✘)
  }
  if (t->type == "sWN") {
    if (options_.require_login && !c->logged_in)
      return Error(0x0A);  // as a real device after a failed login
    return w.TrailingSpace().payload();
  }
  if (t->type == "sEN") {
    const uint8_t on = args.U8("on");
    if (t->name != "LMDscandata") return Error(0x0F);  // EVENTREG_UNKNOWNINDEX (✘)
    if (!args.ok() || on > 1) return Error(0x08);      // BUFFER_UNDERFLOW: too few parameters
    c->streaming = on == 1;
    return w.U8(on).payload();
  }
  return Error(0x0C);
}

void SickEmulator::ServeScan() {
  ++stats_.scans;
  const uint32_t now_us = DeviceMicros();
  for (auto& c : clients_) {
    if (!c->streaming || !measuring_ || faults_.stall) continue;
    const uint16_t counter = c->telegram_counter++;
    if (Chance(faults_.drop_probability)) {
      ++stats_.dropped_scans;
      continue;
    }
    if (c->pending.size() > kMaxPendingBytes) {
      ++stats_.dropped_scans;
      continue;
    }
    std::string framed = FrameTelegram(
        options_.dialect, EncodeLmdScanData(options_.dialect, RenderScanLocked(counter, now_us)));
    if (options_.dialect == Dialect::kColaB && Chance(faults_.bad_checksum_probability)) {
      framed.back() = static_cast<char>(framed.back() ^ 0x5A);
      ++stats_.bad_checksums;
    }
    ++stats_.scan_telegrams;
    Send(c.get(), std::move(framed));
  }
  ++scan_counter_;
}

void SickEmulator::Send(Client* c, std::string framed) {
  if (Chance(faults_.garbage_probability)) {
    // Never 02 or 03, so that a CoLa-A telegram is not started or ended by
    // it; CoLa-B must skip it by the magic.
    const int n = std::uniform_int_distribution<int>(1, 40)(rng_);
    for (int i = 0; i < n; ++i) {
      const uint8_t b = static_cast<uint8_t>(4 + rng_() % 252);
      c->pending.push_back(static_cast<char>(b));
    }
    stats_.garbage_bytes += static_cast<uint64_t>(n);
  }
  c->pending += framed;
  Flush(c);
}

void SickEmulator::Flush(Client* c) {
  while (!c->pending.empty()) {
    size_t n = c->pending.size();
    if (faults_.split_writes)
      n = std::min<size_t>(n, std::uniform_int_distribution<size_t>(1, 300)(rng_));
    const ssize_t sent = send(c->fd.get(), c->pending.data(), n, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (sent < 0) return;  // full (or gone: the next read finds out)
    c->pending.erase(0, static_cast<size_t>(sent));
  }
}

}  // namespace legd::sick
