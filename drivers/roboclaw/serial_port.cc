#include "drivers/roboclaw/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "base/clock.h"
#include "base/status_macros.h"

namespace legd::roboclaw {
namespace {

absl::StatusOr<speed_t> Baud(int baud) {
  switch (baud) {
    case 2400:
      return B2400;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    default:
      return absl::InvalidArgumentError(absl::StrCat(
          "baud ", baud,
          " is not a RoboClaw rate (2400, 9600, 19200, 38400, 57600, 115200, 230400, 460800)"));
  }
}

}  // namespace

absl::StatusOr<SerialPort> SerialPort::Open(const std::string& device, int baud) {
  ASSIGN_OR_RETURN(auto speed, Baud(baud));
  net::UniqueFd fd(::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK));
  if (!fd.valid()) {
    const std::string msg = absl::StrCat("cannot open ", device, ": ", std::strerror(errno));
    return errno == ENOENT ? absl::NotFoundError(msg) : absl::UnavailableError(msg);
  }
  termios t{};
  if (tcgetattr(fd.get(), &t) != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat(device, " is not a serial device: ", std::strerror(errno)));
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (tcsetattr(fd.get(), TCSANOW, &t) != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("cannot configure ", device, ": ", std::strerror(errno)));
  }
  return SerialPort(std::move(fd));
}

// Beyond this a wait's milliseconds would overflow poll()'s int.
constexpr absl::Duration kLongestWait = absl::Hours(1);

absl::Status SerialPort::Write(const std::vector<uint8_t>& bytes, absl::Duration timeout) {
  timeout = std::min(timeout, kLongestWait);
  const MonoTime end = RealClock::SteadyNow() + timeout;
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN)
        return absl::UnavailableError(absl::StrCat("serial write: ", std::strerror(errno)));
      const absl::Duration left = end - RealClock::SteadyNow();
      if (left <= absl::ZeroDuration()) {
        return absl::DeadlineExceededError(
            absl::StrCat("serial write: the port took ", done, " of ", bytes.size(), " bytes in ",
                         absl::FormatDuration(timeout), " (it stopped draining)"));
      }
      pollfd p{fd_.get(), POLLOUT, 0};
      poll(&p, 1, static_cast<int>(absl::ToInt64Milliseconds(left)) + 1);
      continue;
    }
    done += static_cast<size_t>(n);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<uint8_t>> SerialPort::Read(size_t n, absl::Duration timeout) {
  std::vector<uint8_t> out;
  timeout = std::min(timeout, kLongestWait);
  // On the steady clock: a wall-clock step neither cuts nor stretches it.
  const MonoTime end = RealClock::SteadyNow() + timeout;
  while (out.size() < n) {
    // Past the deadline the port is still looked at once, without waiting:
    // a reader the host woke late takes an answer that came in time.
    const absl::Duration left = std::max(end - RealClock::SteadyNow(), absl::ZeroDuration());
    pollfd p{fd_.get(), POLLIN, 0};
    const int wait_ms =
        left > absl::ZeroDuration() ? static_cast<int>(absl::ToInt64Milliseconds(left)) + 1 : 0;
    const int rc = poll(&p, 1, wait_ms);
    if (rc < 0 && errno != EINTR)
      return absl::UnavailableError(absl::StrCat("serial poll: ", std::strerror(errno)));
    if (rc == 0 && left == absl::ZeroDuration()) break;
    if (rc <= 0) continue;
    if (p.revents & (POLLHUP | POLLERR)) {
      if (!(p.revents & POLLIN))
        return absl::UnavailableError("the serial device is gone (hang-up)");
    }
    uint8_t buf[64];
    const ssize_t got = ::read(fd_.get(), buf, std::min(sizeof(buf), n - out.size()));
    if (got < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return absl::UnavailableError(absl::StrCat("serial read: ", std::strerror(errno)));
    }
    if (got == 0) return absl::UnavailableError("the serial device is gone (end of file)");
    out.insert(out.end(), buf, buf + got);
  }
  return out;
}

void SerialPort::Flush() { tcflush(fd_.get(), TCIFLUSH); }

void SerialPort::DiscardOutput() { tcflush(fd_.get(), TCOFLUSH); }

}  // namespace legd::roboclaw
