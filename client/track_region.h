#pragma once

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "legd/v1/perception_service.pb.h"

namespace legd::client {

// legctl's --region: "XMIN,XMAX,YMIN,YMAX", metres in the request's frame.
// INVALID_ARGUMENT unless it is four finite numbers; the daemon checks
// their ranges and order.
absl::StatusOr<v1::TrackRegion> ParseTrackRegion(absl::string_view text);

}  // namespace legd::client
