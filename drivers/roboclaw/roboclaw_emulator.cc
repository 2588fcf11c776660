#include "drivers/roboclaw/roboclaw_emulator.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/roboclaw/packet.h"

namespace legd::roboclaw {
namespace {

constexpr absl::Duration kInterByteTimeout = absl::Milliseconds(10);
constexpr double kWheelTimeConstantS = 0.05;

// Data bytes after addr+cmd for the write commands the emulator knows.
int WriteDataBytes(uint8_t cmd) {
  switch (cmd) {
    case kSetSerialTimeout:
      return 1;
    case kSpeedM1M2:
      return 8;
    case kSpeedAccelM1M2:
      return 12;
    default:
      return -1;
  }
}

}  // namespace

absl::StatusOr<std::unique_ptr<RoboClawEmulator>> RoboClawEmulator::Start(uint8_t address,
                                                                          std::string link_path,
                                                                          const Clock* clock) {
  std::unique_ptr<RoboClawEmulator> e(new RoboClawEmulator(address, std::move(link_path), clock));
  {
    legd::MutexLock l(&e->mu_);
    RETURN_IF_ERROR(e->OpenPty());
  }
  e->thread_ = std::thread([p = e.get()] { p->Loop(); });
  return e;
}

absl::Status RoboClawEmulator::OpenPty() {
  const int m = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
    if (m >= 0) close(m);
    return absl::UnavailableError(absl::StrCat("cannot create a pty: ", std::strerror(errno)));
  }
  char name[128] = {};
  if (ptsname_r(m, name, sizeof(name)) != 0) {
    close(m);
    return absl::UnavailableError("ptsname failed");
  }
  fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
  if (!link_path_.empty()) {
    // Re-pointed atomically: a driver reopening the link never sees it
    // missing.
    const std::string tmp = link_path_ + ".new";
    unlink(tmp.c_str());
    if (symlink(name, tmp.c_str()) != 0 || rename(tmp.c_str(), link_path_.c_str()) != 0) {
      close(m);
      return absl::UnavailableError(
          absl::StrCat("cannot link ", link_path_, ": ", std::strerror(errno)));
    }
  }
  master_ = m;
  pty_ = name;
  unplugged_ = false;
  last_valid_ = clock_->Monotonic();
  wheels_.line_read_at = clock_->Now();
  return absl::OkStatus();
}

RoboClawEmulator::RoboClawEmulator(uint8_t address, std::string link_path, const Clock* clock)
    : address_(address),
      link_path_(std::move(link_path)),
      clock_(clock != nullptr ? clock : &HostClock()) {}

RoboClawEmulator::~RoboClawEmulator() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
  legd::MutexLock l(&mu_);
  if (!unplugged_) close(master_);
  if (!link_path_.empty()) unlink(link_path_.c_str());
}

std::string RoboClawEmulator::device() const {
  if (!link_path_.empty()) return link_path_;
  legd::MutexLock l(&mu_);
  return pty_;
}

absl::Status RoboClawEmulator::Replug() {
  // The loop ends on its own once unplugged.
  if (thread_.joinable()) thread_.join();
  {
    legd::MutexLock l(&mu_);
    if (!unplugged_) return absl::FailedPreconditionError("replug: not unplugged");
    wheels_.serial_timed_out = false;
    wheels_.last_commanded_qpps = {0, 0};  // a fresh device has heard nothing yet
    RETURN_IF_ERROR(OpenPty());
  }
  thread_ = std::thread([this] { Loop(); });
  return absl::OkStatus();
}

RoboClawEmulator::Wheels RoboClawEmulator::wheels() const {
  legd::MutexLock l(&mu_);
  return wheels_;
}

void RoboClawEmulator::SetFaults(const Faults& f) {
  legd::MutexLock l(&mu_);
  faults_ = f;
}

void RoboClawEmulator::SetEStop(bool on) {
  legd::MutexLock l(&mu_);
  status_ = on ? (status_ | kEStop) : (status_ & ~static_cast<uint32_t>(kEStop));
  if (on) wheels_.target_qpps = {0, 0};
}

void RoboClawEmulator::Unplug() {
  legd::MutexLock l(&mu_);
  if (!unplugged_) close(master_);
  unplugged_ = true;
  // Unplugged motors coast to a stop, and no command of the host's holds
  // any more: what it sent before is not a command it is giving now (a
  // test sampling "the controller is commanded motion" must not see one).
  wheels_.target_qpps = {0, 0};
  wheels_.last_commanded_qpps = {0, 0};
  wheels_.line_read_at = clock_->Now();
}

void RoboClawEmulator::Handle(const std::vector<uint8_t>& p, std::vector<uint8_t>* reply,
                              size_t* consumed) {
  *consumed = 0;
  if (p.size() < 2) return;
  if (p[0] != address_) {
    *consumed = 1;  // not for us: resynchronise on the next byte
    return;
  }
  const uint8_t cmd = p[1];
  const auto read_reply = [&](std::vector<uint8_t> data) {
    const uint8_t head[] = {address_, cmd};
    PutU16(&data, Crc16(data, Crc16(head)));
    if (faults_.corrupt_replies) data.back() ^= 0x5A;
    *reply = std::move(data);
    *consumed = 2;
  };
  switch (cmd) {
    case kReadMainBattery: {
      std::vector<uint8_t> d;
      PutU16(&d, 121);  // 12.1 V
      return read_reply(d);
    }
    case kReadEncoders: {
      std::vector<uint8_t> d;
      PutU32(&d, static_cast<uint32_t>(static_cast<int32_t>(wheels_.encoder[0])));
      PutU32(&d, static_cast<uint32_t>(static_cast<int32_t>(wheels_.encoder[1])));
      return read_reply(d);
    }
    case kReadStatus: {
      std::vector<uint8_t> d;
      PutU32(&d, status_);
      return read_reply(d);
    }
    default:
      break;
  }
  const int n = WriteDataBytes(cmd);
  if (n < 0) {
    *consumed = 2;  // unknown command: ignored, as the device does
    return;
  }
  if (p.size() < static_cast<size_t>(n) + 4) return;  // wait for the rest
  *consumed = static_cast<size_t>(n) + 4;
  const uint16_t crc = Crc16(absl::MakeConstSpan(p.data(), static_cast<size_t>(n) + 2));
  if (crc != GetU16(p.data() + n + 2)) {
    ++wheels_.bad_crc;  // invalid packets get no reply at all
    return;
  }
  ++wheels_.valid_packets;
  last_valid_ = clock_->Monotonic();
  wheels_.serial_timed_out = false;
  const uint8_t* d = p.data() + 2;
  if (cmd == kSetSerialTimeout) {
    wheels_.serial_timeout_ms = d[0] * 100;
  } else {
    const size_t at = cmd == kSpeedAccelM1M2 ? 4 : 0;
    wheels_.last_commanded_qpps = {static_cast<int32_t>(GetU32(d + at)),
                                   static_cast<int32_t>(GetU32(d + at + 4))};
    // The E-stop input holds the motors whatever the host asks.
    if ((status_ & kEStop) == 0) wheels_.target_qpps = wheels_.last_commanded_qpps;
  }
  if (!faults_.drop_acks) *reply = {kAck};
}

void RoboClawEmulator::Loop() {
  std::vector<uint8_t> pending;
  MonoTime last_byte = clock_->Monotonic(), last_step = last_byte;
  for (;;) {
    int fd;
    {
      legd::MutexLock l(&mu_);
      if (stop_ || unplugged_) return;
      fd = master_;
    }
    // Unplug may close fd meanwhile: poll then returns at once, and the
    // check under the lock below ends the loop.
    pollfd pfd{fd, POLLIN, 0};
    poll(&pfd, 1, 2);
    const MonoTime now = clock_->Monotonic();
    const absl::Time wall_now = clock_->Now();
    legd::MutexLock l(&mu_);
    if (unplugged_) return;
    uint8_t buf[256];
    const ssize_t got = read(master_, buf, sizeof(buf));
    if (got < static_cast<ssize_t>(sizeof(buf))) wheels_.line_read_at = wall_now;  // drained
    if (got > 0) {
      if (now - last_byte > kInterByteTimeout)
        pending.clear();  // a stale partial packet is discarded
      pending.insert(pending.end(), buf, buf + got);
      last_byte = now;
    }
    for (;;) {
      std::vector<uint8_t> reply;
      size_t consumed = 0;
      Handle(pending, &reply, &consumed);
      if (!reply.empty()) (void)!write(master_, reply.data(), reply.size());
      if (consumed == 0) break;
      pending.erase(pending.begin(), pending.begin() + static_cast<long>(consumed));
    }
    // The device's own safety: no valid packet within the serial timeout stops both motors.
    if (wheels_.serial_timeout_ms > 0 &&
        now - last_valid_ > absl::Milliseconds(wheels_.serial_timeout_ms)) {
      wheels_.target_qpps = {0, 0};
      wheels_.serial_timed_out = true;
    }
    const double dt = absl::ToDoubleSeconds(now - last_step);
    last_step = now;
    for (int i = 0; i < 2; ++i) {
      wheels_.speed_qpps[i] += (wheels_.target_qpps[i] - wheels_.speed_qpps[i]) *
                               std::min(1.0, dt / kWheelTimeConstantS);
      encoder_exact_[i] += wheels_.speed_qpps[i] * dt;
      wheels_.encoder[i] = static_cast<int64_t>(std::llround(encoder_exact_[i]));
    }
  }
}

}  // namespace legd::roboclaw
