#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "drivers/net/socket.h"

namespace legd::roboclaw {

// A serial device in raw mode (termios: no echo, no line discipline, 8N1,
// no flow control) at one of the RoboClaw's baud rates.
class SerialPort {
 public:
  // NOT_FOUND for a missing device, INVALID_ARGUMENT for an unsupported baud.
  static absl::StatusOr<SerialPort> Open(const std::string& device, int baud);

  // Writes all of `bytes` unless `timeout` passes first: DEADLINE_EXCEEDED
  // then (a port that stopped draining is a fault, not a hang);
  // UNAVAILABLE when the device is gone.
  absl::Status Write(const std::vector<uint8_t>& bytes, absl::Duration timeout);
  // Reads exactly n bytes unless `timeout` passes first (then returns what
  // came); UNAVAILABLE when the device is gone.
  absl::StatusOr<std::vector<uint8_t>> Read(size_t n, absl::Duration timeout);
  // Drops whatever is waiting (before a request, as the libraries do).
  void Flush();
  // Drops what was written but not yet sent (a command abandoned).
  void DiscardOutput();

 private:
  explicit SerialPort(net::UniqueFd fd) : fd_(std::move(fd)) {}
  net::UniqueFd fd_;
};

}  // namespace legd::roboclaw
