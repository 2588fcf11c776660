#include "drivers/hokuyo/scip_link.h"

#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd::hokuyo {
namespace {

constexpr absl::Duration kPoll = absl::Milliseconds(100);

}  // namespace

ScipLink::ScipLink(net::UniqueFd fd, const Clock* clock, std::function<bool()> stopping)
    : fd_(std::move(fd)), clock_(clock), stopping_(std::move(stopping)), dating_(*clock) {
  net::StampReceives(fd_.get());
}

absl::Status ScipLink::Send(absl::string_view command) {
  const std::string line = absl::StrCat(command, "\n");
  size_t sent = 0;
  while (sent < line.size()) {
    // Never blocks: a command is a few bytes, so a send buffer too full
    // for one means a peer that stopped reading long ago, and a blocking
    // send would hold Stop() until TCP gives up, minutes later.
    const ssize_t n =
        send(fd_.get(), line.data() + sent, line.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      return absl::UnavailableError(absl::StrCat("sending ", command, ": ", std::strerror(errno)));
    }
    sent += static_cast<size_t>(n);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<ScipLink::ReadTimes>> ScipLink::ReadSome(absl::Duration poll,
                                                                      std::string* bytes) {
  ASSIGN_OR_RETURN(auto readable, dating_.AwaitReadable(fd_.get(), poll));
  if (!readable) return std::optional<ReadTimes>();
  char buf[16 * 1024];
  const net::Received got = net::ReceiveStamped(fd_.get(), buf, sizeof(buf));
  const ssize_t n = got.bytes;
  const int error = got.error;
  // Read before anything is done with the bytes: a scan's age counts from
  // here, and decoding must not make it look younger.
  ReadTimes t;
  t.returned = clock_->Monotonic();
  t.arrival = dating_.Dated(fd_.get(), t.returned, got.kernel_stamp);
  if (n == 0) return absl::UnavailableError("the sensor closed the connection");
  if (n < 0) {
    if (error == EINTR || error == EAGAIN) return std::optional<ReadTimes>();
    return absl::UnavailableError(absl::StrCat("reading from the sensor: ", std::strerror(error)));
  }
  bytes->append(buf, static_cast<size_t>(n));
  last_read_ = t;
  return std::optional<ReadTimes>(t);
}

absl::StatusOr<ScipReply> ScipLink::Await(absl::string_view echo_prefix, absl::Duration timeout) {
  const MonoTime deadline = clock_->Monotonic() + timeout;
  std::string bytes;
  bool last_look = false;
  for (;;) {
    while (framer_.Next(&block_)) {
      auto reply = ParseScipReply(
          absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(block_.data()), block_.size()));
      // Printable garbage may be glued to the echo (ScipFramer cannot tell
      // it from one): the awaited echo is found anywhere in the line.
      const size_t at = reply.ok() ? reply->echo.find(echo_prefix.data(), 0, echo_prefix.size())
                                   : std::string::npos;
      if (at != std::string::npos) {
        reply->echo.erase(0, at);
        return reply;
      }
      ++stale_;
    }
    if (stopping_()) return absl::CancelledError("stopping");
    if (last_look) {
      return absl::DeadlineExceededError(
          absl::StrCat("no reply to ", echo_prefix, " within ", absl::FormatDuration(timeout)));
    }
    // Past the deadline the socket is still read once, without waiting: a
    // thread the host woke late takes a reply that came in time.
    const absl::Duration left = std::max(deadline - clock_->Monotonic(), absl::ZeroDuration());
    last_look = left == absl::ZeroDuration();
    bytes.clear();
    RETURN_IF_ERROR((ReadSome(std::min(left, kPoll), &bytes)).status());
    framer_.Append(
        absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  }
}

absl::StatusOr<ScipReply> ScipLink::Exchange(absl::string_view command, absl::Duration timeout) {
  RETURN_IF_ERROR(Send(command));
  return Await(command, timeout);
}

}  // namespace legd::hokuyo
