#include "server/rpc/track_filter.h"

#include <algorithm>
#include <cmath>

#include "server/rpc/frame_transform.h"

namespace legd::rpc {
namespace {

TrackFilter Make(v1::CoordinateFrame frame, bool confirmed_only, double max_range_m,
                 const v1::TrackRegion* region) {
  TrackFilter f;
  // Unset means the sensor's frame (streams.proto): one filter, not two.
  f.frame = FrameTransform::FromIndex(FrameTransform::Index(frame));
  f.confirmed_only = confirmed_only;
  if (std::isfinite(max_range_m) && max_range_m > 0) {
    f.max_range_cm = std::max(1, FilterCentimetres(max_range_m));
  }
  if (region != nullptr) {
    f.region = TrackFilter::Box{
        FilterCentimetres(region->x_min_m()), FilterCentimetres(region->x_max_m()),
        FilterCentimetres(region->y_min_m()), FilterCentimetres(region->y_max_m())};
  }
  return f;
}

}  // namespace

TrackFilter TrackFilter::Of(const v1::StreamTracksRequest& r) {
  return Make(r.frame(), r.confirmed_only(), r.max_range_m(),
              r.has_region() ? &r.region() : nullptr);
}

TrackFilter TrackFilter::Of(const v1::GetTracksRequest& r) {
  return Make(r.frame(), r.confirmed_only(), r.max_range_m(),
              r.has_region() ? &r.region() : nullptr);
}

bool TrackFilter::Keeps(bool occluded, double range_m, double x_m, double y_m) const {
  if (confirmed_only && occluded) return false;
  if (max_range_cm > 0 && !(range_m <= max_range_cm / 100.0)) return false;
  if (!region) return true;
  return x_m >= region->x_min_cm / 100.0 && x_m <= region->x_max_cm / 100.0 &&
         y_m >= region->y_min_cm / 100.0 && y_m <= region->y_max_cm / 100.0;
}

}  // namespace legd::rpc
