#include "drivers/roboclaw/roboclaw_motors.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "drivers/roboclaw/packet.h"
#include "proto/config_rules.h"
#include "proto/uri_fields.h"

namespace legd::roboclaw {
namespace {

// After an error the device needs a 10 ms quiet gap to drop a partial packet.
constexpr absl::Duration kQuietGap = absl::Milliseconds(12);
// How often a device that went away is looked for again.
constexpr absl::Duration kReopenEvery = absl::Seconds(1);

}  // namespace

absl::StatusOr<v1::RoboClawMotorsConfig> RoboClawConfigFromUri(const SourceUri& uri) {
  if (uri.path.empty())
    return absl::InvalidArgumentError(
        "roboclaw:// needs a device: "
        "roboclaw:///dev/serial/by-id/usb-03eb_USB_Roboclaw_2x30A-if00");
  v1::RoboClawMotorsConfig c;
  c.set_device(uri.path[0] == '/' ? uri.path : "/" + uri.path);
  RETURN_IF_ERROR(SetFieldsFromUriParams("roboclaw", uri.params, {"device"}, &c));
  return c;
}

RoboClawOptions RoboClawOptionsFrom(const v1::RoboClawMotorsConfig& c) {
  RoboClawOptions o;
  o.device = c.device();
  o.baud = static_cast<int>(c.baud());
  o.address = static_cast<uint8_t>(c.address());
  o.counts_per_rev = c.counts_per_rev();
  o.gear_ratio = c.gear_ratio();
  o.wheel_radius_m = c.wheel_radius_m();
  o.serial_timeout_ms = static_cast<int>(c.serial_timeout_ms());
  return o;
}

absl::StatusOr<RoboClawOptions> RoboClawOptionsFromUri(const SourceUri& uri) {
  ASSIGN_OR_RETURN(auto c, RoboClawConfigFromUri(uri));
  RETURN_IF_ERROR(ValidateConfig(c));
  return RoboClawOptionsFrom(c);
}

absl::StatusOr<SerialPort> RoboClawMotors::Connect(const RoboClawOptions& o) {
  ASSIGN_OR_RETURN(auto port, SerialPort::Open(o.device, o.baud));
  // The device's own watchdog: motors stop if we go quiet.
  const int tenths = std::clamp((o.serial_timeout_ms + 99) / 100, 1, 255);
  RoboClawMotors probe(o, std::move(port));
  if (auto s = probe.WriteWithAck(kSetSerialTimeout, {static_cast<uint8_t>(tenths)}); !s.ok()) {
    return absl::UnavailableError(
        absl::StrCat("roboclaw on ", o.device, " does not answer: ", s.message()));
  }
  return std::move(*probe.port_);
}

absl::StatusOr<std::unique_ptr<RoboClawMotors>> RoboClawMotors::Open(
    const RoboClawOptions& options) {
  ASSIGN_OR_RETURN(auto port, Connect(options));
  return std::unique_ptr<RoboClawMotors>(new RoboClawMotors(options, std::move(port)));
}

absl::Status RoboClawMotors::EnsurePort() {
  if (port_) return absl::OkStatus();
  const MonoTime now = RealClock::SteadyNow();
  if (now < next_reopen_) return port_error_;
  auto port = Connect(o_);
  if (!port.ok()) return PortFailed(port.status());
  port_ = std::move(*port);
  // A replugged controller may have restarted its encoder counts: the next
  // read starts afresh instead of seeing a jump.
  have_counts_ = false;
  commands_ = 0;
  return absl::OkStatus();
}

absl::Status RoboClawMotors::PortFailed(absl::Status why) {
  // What it had not sent must not go out later, ahead of the zero.
  if (port_) port_->DiscardOutput();
  port_.reset();
  next_reopen_ = RealClock::SteadyNow() + kReopenEvery;
  port_error_ = absl::UnavailableError(
      absl::StrCat("roboclaw on ", o_.device, " is gone (retrying every second): ", why.message()));
  return port_error_;
}

absl::Duration RoboClawMotors::WireTime(size_t bytes) const {
  return absl::Seconds(10.0 * static_cast<double>(bytes) / o_.baud);
}

absl::Duration RoboClawMotors::WriteTimeout(size_t bytes) const {
  // The reply timeout again for the driver's buffering: a port that takes
  // longer has stopped draining.
  return WireTime(bytes) + o_.reply_timeout;
}

std::string RoboClawMotors::Describe() const {
  return absl::StrFormat("roboclaw %s at %d baud, address %d, serial timeout %d ms", o_.device,
                         o_.baud, o_.address, o_.serial_timeout_ms);
}

absl::Status RoboClawMotors::WriteWithAck(uint8_t command, const std::vector<uint8_t>& data,
                                          bool motion) {
  RETURN_IF_ERROR(EnsurePort());
  const std::vector<uint8_t> packet = EncodeWrite(o_.address, command, data);
  const auto abandoned = [&] {
    port_->DiscardOutput();
    return absl::CancelledError(
        absl::StrCat("command ", command, " abandoned for an emergency stop"));
  };
  const auto gave_up = [&] {
    port_->DiscardOutput();
    return absl::AbortedError(
        absl::StrCat("command ", command, " given up: the data behind it went stale"));
  };
  if (motion) moving_ = true;  // from its first try on, the device may run it
  absl::Status last;
  for (int attempt = 0; attempt <= o_.retries; ++attempt) {
    if (attempt > 0) absl::SleepFor(kQuietGap);
    // Abandoned only where none of it may have gone out: before a try, or
    // when the port would not take it (its unsent bytes discarded). A
    // command the port took is waited for: its acknowledgement must not be
    // read as the stop's, and the stop's zero follows it within one reply
    // timeout.
    if (motion && Preempted()) return abandoned();
    // Each try only on data fresh until its last byte reaches the device,
    // and a retry (sent later than the command was decided, by the tries
    // before it) until its acknowledgement is due too.
    const absl::Duration left = motion ? MotionLeft() : absl::InfiniteDuration();
    const absl::Duration needed =
        WireTime(packet.size()) + (attempt > 0 ? o_.reply_timeout : absl::ZeroDuration());
    if (left <= needed) return gave_up();
    port_->Flush();
    // A port slow to take it must not put it on the wire once stale: it
    // gets what is left less the packet's own time on the wire.
    const absl::Duration write_for =
        std::min(WriteTimeout(packet.size()), left - WireTime(packet.size()));
    const absl::Status written = port_->Write(packet, write_for);
    if (!written.ok()) {
      if (motion && Preempted()) return abandoned();
      const bool cut_short = write_for < WriteTimeout(packet.size());
      if (cut_short && written.code() == absl::StatusCode::kDeadlineExceeded) return gave_up();
      return PortFailed(written);
    }
    auto ack = port_->Read(1, o_.reply_timeout);
    if (!ack.ok()) return PortFailed(ack.status());  // the device is gone
    if (ack->size() == 1 && (*ack)[0] == kAck) return absl::OkStatus();
    last = absl::UnavailableError(
        ack->empty() ? absl::StrCat("no acknowledgement of command ", command)
                     : absl::StrFormat("command %d answered 0x%02X, not 0xFF", command, (*ack)[0]));
  }
  return absl::Status(last.code(),
                      absl::StrCat(last.message(), " after ", o_.retries + 1, " tries"));
}

absl::StatusOr<std::vector<uint8_t>> RoboClawMotors::ReadCommand(uint8_t command, size_t data_bytes,
                                                                 bool gives_way) {
  RETURN_IF_ERROR(EnsurePort());
  absl::Status last;
  for (int attempt = 0; attempt <= o_.retries; ++attempt) {
    if (attempt > 0) absl::SleepFor(kQuietGap);
    // The wheels may run on the last command while this reads: an
    // emergency stop's zero goes first, and a read that gives way waits no
    // longer than that command's data stays fresh.
    if (moving_ && Preempted())
      return absl::CancelledError(absl::StrCat("read ", command, " gave way to a stop"));
    const absl::Duration left = gives_way && moving_ ? MotionLeft() : absl::InfiniteDuration();
    const absl::Duration wire = WireTime(2) + WireTime(data_bytes + 2);
    if (left <= wire) {
      return absl::AbortedError(
          absl::StrCat("read ", command, " gave way: the wheels' command went stale"));
    }
    port_->Flush();
    const absl::Duration write_for = std::min(WriteTimeout(2), left - wire);
    if (auto s = port_->Write({o_.address, command}, write_for); !s.ok()) {
      if (write_for < WriteTimeout(2) && s.code() == absl::StatusCode::kDeadlineExceeded) {
        return absl::AbortedError(absl::StrCat("read ", command, " gave way: the port was slow"));
      }
      return PortFailed(s);
    }
    // Cut short, a reply that does not come in time fails this try; the
    // next one gives way.
    auto reply = port_->Read(data_bytes + 2, std::min(o_.reply_timeout, left - WireTime(2)));
    if (!reply.ok()) return PortFailed(reply.status());
    auto data = DecodeReadReply(o_.address, command, *reply, data_bytes);
    if (data.ok()) return data;
    last = data.status();
  }
  return absl::Status(last.code(),
                      absl::StrCat(last.message(), " after ", o_.retries + 1, " tries"));
}

absl::Status RoboClawMotors::SetWheelSpeeds(double left_mps, double right_mps) {
  const auto left = SpeedToQpps(left_mps, o_.wheel_radius_m, o_.counts_per_rev, o_.gear_ratio);
  const auto right = SpeedToQpps(right_mps, o_.wheel_radius_m, o_.counts_per_rev, o_.gear_ratio);
  if (!left.ok() || !right.ok()) {
    // Nothing is sent; the caller's fault path stops the wheels with a zero.
    return !left.ok() ? left.status() : right.status();
  }
  const bool stop = *left == 0 && *right == 0;
  // After an emergency stop nothing moves the wheels until a zero is out.
  if (!stop && Preempted())
    return absl::CancelledError("no motion until the emergency stop's zero is written");
  const uint64_t preempts = preempts_.load();
  std::vector<uint8_t> data;
  PutU32(&data, static_cast<uint32_t>(*left));
  PutU32(&data, static_cast<uint32_t>(*right));
  // M1 is the left wheel, M2 the right.
  RETURN_IF_ERROR(WriteWithAck(kSpeedM1M2, data, /*motion=*/!stop));
  if (stop) {
    moving_ = false;
    preempts_answered_ = preempts;
  }
  if (++commands_ % o_.status_every == 0) {
    // Never gives way: it is how a fault the controller reports (E-stop,
    // errors, a line that corrupts every reply) stops the wheels. Bounded by
    // its tries; a reply comes within a millisecond or two.
    ASSIGN_OR_RETURN(auto status, ReadStatus());
    if (status & kStopBits) {
      if (WriteWithAck(kSpeedM1M2, std::vector<uint8_t>(8, 0)).ok()) moving_ = false;
      return absl::FailedPreconditionError(
          absl::StrFormat("roboclaw reports %s (status 0x%08X)",
                          (status & kEStop) ? "E-stop" : "an error", status));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::pair<int32_t, int32_t>> RoboClawMotors::ReadEncoders() {
  ASSIGN_OR_RETURN(auto d, ReadCommand(kReadEncoders, 8, /*gives_way=*/true));
  return std::make_pair(static_cast<int32_t>(GetU32(d.data())),
                        static_cast<int32_t>(GetU32(d.data() + 4)));
}

absl::StatusOr<motors::MotorInterface::WheelTravel> RoboClawMotors::ReadWheelTravel() {
  ASSIGN_OR_RETURN(auto counts, ReadEncoders());
  if (have_counts_) {
    // Differences in 32 bits survive the counters' wrap-around.
    left_counts_ += static_cast<int32_t>(static_cast<uint32_t>(counts.first) -
                                         static_cast<uint32_t>(last_counts_.first));
    right_counts_ += static_cast<int32_t>(static_cast<uint32_t>(counts.second) -
                                          static_cast<uint32_t>(last_counts_.second));
  }
  have_counts_ = true;
  last_counts_ = counts;
  return WheelTravel{
      CountsToMetres(left_counts_, o_.wheel_radius_m, o_.counts_per_rev, o_.gear_ratio),
      CountsToMetres(right_counts_, o_.wheel_radius_m, o_.counts_per_rev, o_.gear_ratio)};
}

absl::StatusOr<uint32_t> RoboClawMotors::ReadStatus() {
  // Current firmware sends 4 bytes; older ones 2. Try 4, then 2, and keep
  // to the form that answered: every failed try of the other form holds
  // the wheels a reply timeout.
  absl::Status four_byte_error;  // said when neither form has answered yet
  if (status_bytes_ != 2) {
    auto d = ReadCommand(kReadStatus, 4);
    if (d.ok()) {
      status_bytes_ = 4;
      return GetU32(d->data());
    }
    if (status_bytes_ == 4 || d.status().code() == absl::StatusCode::kCancelled) return d.status();
    four_byte_error = d.status();
  }
  auto d2 = ReadCommand(kReadStatus, 2);
  if (!d2.ok()) return four_byte_error.ok() ? d2.status() : four_byte_error;
  status_bytes_ = 2;
  return static_cast<uint32_t>(GetU16(d2->data()));
}

absl::StatusOr<double> RoboClawMotors::ReadBatteryVolts() {
  ASSIGN_OR_RETURN(auto d, ReadCommand(kReadMainBattery, 2));
  return GetU16(d.data()) / 10.0;
}

absl::Status RegisterRoboClawMotors(motors::MotorRegistry* registry) {
  motors::MotorKind k;
  k.name = "roboclaw";
  k.form = "roboclaw://DEVICE?...";
  k.config_case = v1::MotorsConfig::kRoboclaw;
  k.parse = [](const std::string& uri, v1::MotorsConfig* config) -> absl::Status {
    ASSIGN_OR_RETURN(auto parsed, ParseSourceUri(uri));
    ASSIGN_OR_RETURN(auto c, RoboClawConfigFromUri(parsed));
    *config->mutable_roboclaw() = std::move(c);
    return absl::OkStatus();
  };
  k.create = [](const v1::MotorsConfig& config,
                motors::MotorContext) -> absl::StatusOr<std::unique_ptr<motors::MotorInterface>> {
    ASSIGN_OR_RETURN(auto motors, RoboClawMotors::Open(RoboClawOptionsFrom(config.roboclaw())));
    return std::unique_ptr<motors::MotorInterface>(std::move(motors));
  };
  return registry->Register(std::move(k));
}

}  // namespace legd::roboclaw
