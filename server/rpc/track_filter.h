#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "legd/v1/perception_service.pb.h"
#include "legd/v1/streams.pb.h"

namespace legd::rpc {

// A length of a tracks filter in whole centimetres, clamped to +-1000 m (the
// bounds CheckTrackFilter allows; NaN is 0): what filters compare, so the
// check of a region's order is made on it too.
inline int32_t FilterCentimetres(double m) {
  if (!(m == m)) return 0;
  return static_cast<int32_t>(std::lround(std::clamp(m, -1000.0, 1000.0) * 100));
}

// Which of the people a tracks frame holds (StreamTracks, GetTracks): the
// request's filter with its lengths in whole centimetres, so two requests
// that differ below a centimetre share one frame. Positions are in `frame`.
struct TrackFilter {
  struct Box {
    int32_t x_min_cm = 0, x_max_cm = 0, y_min_cm = 0, y_max_cm = 0;
    bool operator==(const Box& o) const {
      return x_min_cm == o.x_min_cm && x_max_cm == o.x_max_cm && y_min_cm == o.y_min_cm &&
             y_max_cm == o.y_max_cm;
    }
  };

  v1::CoordinateFrame frame = v1::FRAME_SENSOR;  // FRAME_UNSPECIFIED is FRAME_SENSOR
  bool confirmed_only = false;
  int32_t max_range_cm = 0;  // 0: any range; a range under 5 mm is 1 cm, not off
  std::optional<Box> region;

  // From a request whose fields passed CheckTrackFilter and CheckFrame.
  static TrackFilter Of(const v1::StreamTracksRequest& r);
  static TrackFilter Of(const v1::GetTracksRequest& r);

  // Whether it selects by place (a range or a region), beyond a frame and
  // confirmed_only.
  bool by_place() const { return max_range_cm > 0 || region.has_value(); }
  // Whether a person in `state`, `range_m` from the sensor and at (x_m, y_m)
  // of `frame`, is in the frame.
  bool Keeps(bool occluded, double range_m, double x_m, double y_m) const;

  bool operator==(const TrackFilter& o) const {
    return frame == o.frame && confirmed_only == o.confirmed_only &&
           max_range_cm == o.max_range_cm && region == o.region;
  }
};

}  // namespace legd::rpc
