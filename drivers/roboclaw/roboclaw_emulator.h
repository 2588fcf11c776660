#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"

namespace legd::roboclaw {

// An emulated RoboClaw on a pseudo-terminal (device-protocols.md §B2, §B4):
// packet serial with CRC-16, the 0xFF acknowledgement, the 10 ms
// inter-byte timeout, commands 14, 24, 37, 40, 78 and 90, first-order wheel
// dynamics (time constant 50 ms) integrating the encoders, and its own
// serial timeout that stops both motors. Faults for tests: missing acks,
// corrupt replies, the E-stop input, and the device going away.
class RoboClawEmulator {
 public:
  struct Faults {
    bool drop_acks = false;
    bool corrupt_replies = false;
  };
  struct Wheels {
    std::array<int32_t, 2> target_qpps{};
    std::array<int32_t, 2> last_commanded_qpps{};  // by the host, whatever the timeout did since
    std::array<double, 2> speed_qpps{};
    std::array<int64_t, 2> encoder{};
    bool serial_timed_out = false;
    int serial_timeout_ms = 0;
    uint64_t valid_packets = 0;
    uint64_t bad_crc = 0;
    // When the line was last drained: the state holds every command the
    // host wrote before then (a reader of it that ran late still knows
    // what the host had commanded by when).
    absl::Time line_read_at;
  };

  // With `link_path`, also a symlink there to the pty (as udev makes
  // /dev/serial/by-id/...), which Replug re-points.
  // `clock`: the device's time (its serial timeout and wheel physics on the
  // monotonic reading, `line_read_at` on the wall reading); must outlive
  // the emulator; nullptr: the host's.
  static absl::StatusOr<std::unique_ptr<RoboClawEmulator>> Start(uint8_t address = 0x80,
                                                                 std::string link_path = "",
                                                                 const Clock* clock = nullptr);
  ~RoboClawEmulator();

  // What the driver opens: the symlink when there is one, else the pty
  // (e.g. /dev/pts/5).
  std::string device() const;
  Wheels wheels() const;
  void SetFaults(const Faults& f);
  void SetEStop(bool on);
  // Closes the pty: the device is gone.
  void Unplug();
  // After Unplug: the device is back, on a new pty (the symlink follows).
  // Wheel state and faults carry over; the serial timeout starts afresh.
  absl::Status Replug();

 private:
  RoboClawEmulator(uint8_t address, std::string link_path, const Clock* clock);
  // A new pty as the device (and the symlink pointed at it).
  absl::Status OpenPty() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void Loop();
  void Handle(const std::vector<uint8_t>& packet, std::vector<uint8_t>* reply, size_t* consumed)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const uint8_t address_;
  const std::string link_path_;
  const Clock* const clock_;
  mutable legd::Mutex mu_;
  int master_ ABSL_GUARDED_BY(mu_) = -1;
  std::string pty_ ABSL_GUARDED_BY(mu_);
  Wheels wheels_ ABSL_GUARDED_BY(mu_);
  std::array<double, 2> encoder_exact_ ABSL_GUARDED_BY(mu_){};
  Faults faults_ ABSL_GUARDED_BY(mu_);
  uint32_t status_ ABSL_GUARDED_BY(mu_) = 0;
  MonoTime last_valid_ ABSL_GUARDED_BY(mu_);
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  bool unplugged_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd::roboclaw
