#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/source_uri.h"
#include "drivers/motors/motor_interface.h"
#include "drivers/motors/motor_registry.h"
#include "drivers/roboclaw/serial_port.h"
#include "legd/v1/motors.pb.h"

namespace legd::roboclaw {

struct RoboClawOptions {
  std::string device;
  int baud = 115200;
  uint8_t address = 0x80;        // 0x80..0x87
  double counts_per_rev = 2048;  // quadrature counts per motor revolution
  double gear_ratio = 30;        // motor revolutions per wheel revolution
  double wheel_radius_m = 0.08;
  int serial_timeout_ms = 500;  // the device stops the motors after this without a valid packet
  absl::Duration reply_timeout = absl::Milliseconds(20);
  int retries = 2;       // after the first try
  int status_every = 5;  // check cmd 90 every this many speed commands (50 ms at 100 Hz)
};

// roboclaw://DEVICE?baud=&address=&counts_per_rev=&gear_ratio=&wheel_radius_m=&serial_timeout_ms=
// into the typed options: the device and the keys' types.
absl::StatusOr<v1::RoboClawMotorsConfig> RoboClawConfigFromUri(const SourceUri& uri);
// The driver's options from the typed ones (which passed the schema's rules).
RoboClawOptions RoboClawOptionsFrom(const v1::RoboClawMotorsConfig& config);
// Both, with the schema's rules between: what a URI alone gives.
absl::StatusOr<RoboClawOptions> RoboClawOptionsFromUri(const SourceUri& uri);

// Both wheels through a RoboClaw in packet serial mode (device-protocols.md
// §B2): the serial timeout set at start-up (cmd 14), both speeds in one
// command (37) in QPPS, every write acknowledged (0xFF) or retried after
// 10 ms, the status (cmd 90, 4 or 2 bytes) checked every few commands. No
// ack after the retries, a CRC error, the E-stop bit or any error bit, or
// the device gone is an error - the motion loop then stops commanding.
// When the device goes away (unplugged: the port reports an I/O error) the
// port is closed and reopened by path at most once a second, the serial
// timeout set again; a udev by-id symlink makes a replugged controller
// come back under the same name.
class RoboClawMotors final : public motors::MotorInterface {
 public:
  static absl::StatusOr<std::unique_ptr<RoboClawMotors>> Open(const RoboClawOptions& options);

  absl::Status SetWheelSpeeds(double left_mps, double right_mps) override;
  std::string Describe() const override;
  // From the encoders (cmd 78), unwrapping their int32 counts.
  absl::StatusOr<WheelTravel> ReadWheelTravel() override;
  // Checked before each try of a motion command and after each of its
  // waits (a write to a port that stopped draining, a reply): abandoned
  // within one reply timeout, its unsent bytes discarded.
  void Preempt() override { ++preempts_; }
  // Asked before each try of a motion command (the first needs its time on
  // the wire left, a retry that and a reply timeout; a slow port gets no
  // longer than what is left), and before each try of an encoder read
  // while the wheels may run on one (its waits cut to what is left). A
  // missing acknowledgement of a first try holds the zero up to one reply
  // timeout, as for an emergency stop; the status read does not ask (it is
  // how a fault stops the wheels), so a failing one holds the zero for its
  // tries. Reads while the wheels may run give way to an emergency stop.
  void SetMotionGate(MotionGate gate) override { may_move_ = std::move(gate); }

  // Both encoders (cmd 78), wrapping int32 counts.
  absl::StatusOr<std::pair<int32_t, int32_t>> ReadEncoders();
  absl::StatusOr<uint32_t> ReadStatus();
  absl::StatusOr<double> ReadBatteryVolts();

 private:
  RoboClawMotors(RoboClawOptions o, SerialPort port) : o_(std::move(o)), port_(std::move(port)) {}
  // Opens the device and sets its serial timeout (cmd 14).
  static absl::StatusOr<SerialPort> Connect(const RoboClawOptions& o);
  // How long writing `bytes` may take at the configured baud.
  absl::Duration WriteTimeout(size_t bytes) const;
  // A port to talk through: the open one, or a reopened one once a second
  // after the device went away. UNAVAILABLE while it stays away.
  absl::Status EnsurePort();
  // Remembers that the port failed or would not reopen (an I/O error, not
  // a protocol error): closed, retried a second later.
  absl::Status PortFailed(absl::Status why);
  // `motion`: a command an emergency stop abandons (CANCELLED).
  absl::Status WriteWithAck(uint8_t command, const std::vector<uint8_t>& data, bool motion = false);
  bool Preempted() const { return preempts_.load() != preempts_answered_; }
  // The gate's answer (forever without one).
  absl::Duration MotionLeft() const { return may_move_ ? may_move_() : absl::InfiniteDuration(); }
  // How long `bytes` take on the wire at the baud (10 bits a byte, 8N1).
  absl::Duration WireTime(size_t bytes) const;
  // `gives_way`: the read (of the encoders) is given up (ABORTED) rather
  // than hold the zero once the wheels' command is about to go stale.
  absl::StatusOr<std::vector<uint8_t>> ReadCommand(uint8_t command, size_t data_bytes,
                                                   bool gives_way = false);

  const RoboClawOptions o_;
  std::optional<SerialPort> port_;
  // On the monotonic clock: a wall-clock step back must not hold off
  // reopening a replugged controller.
  MonoTime next_reopen_;
  absl::Status port_error_;
  int commands_ = 0;
  MotionGate may_move_;
  int status_bytes_ = 0;  // the status form the firmware answered (4 or 2), 0 until one did
  // A motion command may be running on the device: set before a motion
  // command's first try, cleared only by an acknowledged zero.
  bool moving_ = false;
  // Preempt() calls, and how many of them a zero written since answers: a
  // call during the zero's own write is not answered by it.
  std::atomic<uint64_t> preempts_{0};
  uint64_t preempts_answered_ = 0;
  bool have_counts_ = false;
  std::pair<int32_t, int32_t> last_counts_{0, 0};
  int64_t left_counts_ = 0, right_counts_ = 0;
};

// roboclaw://DEVICE?baud=&address=&... (RoboClawConfigFromUri, RoboClawOptionsFrom).
absl::Status RegisterRoboClawMotors(motors::MotorRegistry* registry);

}  // namespace legd::roboclaw
