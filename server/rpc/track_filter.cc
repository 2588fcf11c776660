#include "server/rpc/track_filter.h"

#include <algorithm>
#include <cmath>

namespace legd::rpc {
namespace {

int32_t Centimetres(double m) { return static_cast<int32_t>(std::lround(m * 100)); }

TrackFilter Make(v1::CoordinateFrame frame, bool confirmed_only, double max_range_m,
                 const v1::TrackRegion* region) {
  TrackFilter f;
  f.frame = frame;
  f.confirmed_only = confirmed_only;
  if (std::isfinite(max_range_m) && max_range_m > 0) {
    f.max_range_cm = std::max(1, Centimetres(std::min(max_range_m, 1000.0)));
  }
  if (region != nullptr) {
    f.region = TrackFilter::Box{Centimetres(region->x_min_m()), Centimetres(region->x_max_m()),
                                Centimetres(region->y_min_m()), Centimetres(region->y_max_m())};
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
