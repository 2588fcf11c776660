#pragma once

#include <optional>

#include "absl/time/time.h"

namespace legd::rpc {

// How much longer than usual a fed scan took to be read. gRPC receives a
// client's messages ahead of the reader (its flow-control window, the
// socket), so a scan read now may have arrived long ago; stamping it "now"
// would make old data look fresh to the motion rule. The feeder's own
// stamps show it: a scan read later after its acquisition than the feed's
// least lag waited that much longer, and is made that much older. Only ever
// older, so a feeder's clock can stop the wheels sooner, never later. The
// least lag may rise by at most 1 ms a second, so two clocks drifting apart
// (~50 ppm) do not age every scan more and more over hours.
class FeedLag {
 public:
  // `acquired`: the feeder's stamp; `read`: when legd read the scan, on
  // its steady wall time. Never negative.
  absl::Duration Excess(absl::Time acquired, absl::Time read) {
    const absl::Duration lag = read - acquired;
    if (least_) {
      const absl::Duration allowed_rise = (read - last_read_) * kMaxRise;
      least_ = std::min(lag, *least_ + std::max(allowed_rise, absl::ZeroDuration()));
    } else {
      least_ = lag;
    }
    last_read_ = read;
    return lag - *least_;
  }

 private:
  static constexpr double kMaxRise = 1e-3;  // 1 ms a second
  std::optional<absl::Duration> least_;
  absl::Time last_read_;
};

}  // namespace legd::rpc
