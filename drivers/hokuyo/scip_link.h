#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "drivers/hokuyo/scip_codec.h"
#include "drivers/hokuyo/scip_framer.h"
#include "drivers/net/read_dating.h"
#include "drivers/net/socket.h"

namespace legd::hokuyo {

// One TCP connection to a SCIP sensor: commands out, reply blocks in, with
// deadlines on the injected clock's monotonic reading. Replies that are not
// the awaited one - scan replies still in flight after QT (pitfall §C11.4),
// late answers to an earlier command, garbage - are skipped and counted.
class ScipLink {
 public:
  // `stopping` is polled about every 0.1 s; when it turns true every wait
  // ends with CANCELLED.
  ScipLink(net::UniqueFd fd, const Clock* clock, std::function<bool()> stopping);

  // Sends `command` and a line feed.
  absl::Status Send(absl::string_view command);
  // Waits up to `timeout` for a reply whose echo starts with `echo_prefix`.
  absl::StatusOr<ScipReply> Await(absl::string_view echo_prefix, absl::Duration timeout);
  // Send, then Await the reply echoing `command`.
  absl::StatusOr<ScipReply> Exchange(absl::string_view command, absl::Duration timeout);

  // When a read's bytes came, bounded both ways.
  struct ReadTimes {
    // The clock as recv returned: never before the bytes arrived, so it is
    // what the minimum-delay sensor clock mapping wants (SensorClock).
    MonoTime returned;
    // No later than the bytes arrived, for ageing what they complete: the
    // same reading, or earlier when the bytes were already waiting
    // (net::ReadDating).
    MonoTime arrival;
  };
  // One read of up to `poll`: its times with the bytes appended to
  // `bytes`, nullopt when nothing came, or an error when the sensor closed
  // the connection or the socket failed.
  absl::StatusOr<std::optional<ReadTimes>> ReadSome(absl::Duration poll, std::string* bytes);
  // Bytes read but not yet taken as replies, for the scan stream, and the
  // times of the read that brought the last of them.
  std::string TakeBuffered() { return framer_.TakeBuffered(); }
  std::optional<ReadTimes> last_read() const { return last_read_; }

  uint64_t stale_replies() const { return stale_; }

 private:
  net::UniqueFd fd_;
  const Clock* const clock_;
  const std::function<bool()> stopping_;
  ScipFramer framer_;
  std::string block_;
  uint64_t stale_ = 0;
  net::ReadDating dating_;
  std::optional<ReadTimes> last_read_;
};

}  // namespace legd::hokuyo
