#include "server/rpc/request_validation.h"

#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "proto/status_details.h"
#include "server/rpc/track_filter.h"

namespace legd::rpc {

absl::Status CheckMaxRate(double max_rate_hz) {
  if (!std::isfinite(max_rate_hz) || max_rate_hz < 0 || max_rate_hz > kMaxRateHz) {
    return FieldError("max_rate_hz", absl::StrCat("max_rate_hz must be in [0, ", kMaxRateHz,
                                                  "] Hz (0 = every frame), got ", max_rate_hz));
  }
  return absl::OkStatus();
}

absl::Status CheckFrame(int frame) {
  if (!v1::CoordinateFrame_IsValid(frame)) {
    return FieldError("frame", absl::StrCat("frame: unknown value ", frame,
                                            " (want FRAME_SENSOR, FRAME_BASE or FRAME_ODOM)"));
  }
  return absl::OkStatus();
}

absl::Status CheckLockTarget(const v1::LockTargetRequest& request) {
  switch (request.target_case()) {
    case v1::LockTargetRequest::kTrackId:
      if (request.track_id() == 0) return FieldError("track_id", "track_id must be non-zero");
      return absl::OkStatus();
    case v1::LockTargetRequest::kNearest:
      if (!request.nearest()) {
        return FieldError("nearest", "nearest must be true when set (or give track_id)");
      }
      return absl::OkStatus();
    default:
      return FieldError("target", "target: set track_id or nearest");
  }
}

absl::Status CheckEmergencyStop(const v1::EmergencyStopRequest& request) {
  if (request.reason().size() > kMaxReasonBytes) {
    return FieldError("reason", absl::StrCat("reason must be at most ", kMaxReasonBytes,
                                             " bytes, got ", request.reason().size()));
  }
  return absl::OkStatus();
}

namespace {

absl::Status CheckPath(const char* field, const std::string& path) {
  if (path.size() > kMaxPathBytes) {
    return FieldError(field, absl::StrCat(field, " must be at most ", kMaxPathBytes, " bytes, got ",
                                          path.size()));
  }
  for (char ch : path) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      return FieldError(field, absl::StrCat(field, " holds a control character"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status CheckModelPath(const std::string& path) { return CheckPath("model_path", path); }

absl::Status CheckStartRecording(const v1::StartRecordingRequest& request) {
  const std::string& path = request.path();
  RETURN_IF_ERROR(CheckPath("path", path));
  // The daemon's working directory is no client's business.
  if (path.empty() || path.front() != '/') return FieldError("path", "path must be absolute");
  if (!absl::EndsWith(path, ".mcap")) return FieldError("path", "path must end in .mcap");
  return absl::OkStatus();
}

absl::Status CheckTrackFilter(double max_range_m, const v1::TrackRegion* region) {
  if (!(max_range_m >= 0 && max_range_m <= kMaxTrackRangeM)) {
    return FieldError("max_range_m", absl::StrCat("max_range_m must be in [0, ", kMaxTrackRangeM,
                                                  "], got ", max_range_m));
  }
  if (region == nullptr) return absl::OkStatus();
  const auto bound = [](absl::string_view name, double v) {
    if (v >= -kMaxTrackRangeM && v <= kMaxTrackRangeM) return absl::OkStatus();
    return FieldError(absl::StrCat("region.", name),
                      absl::StrCat("region.", name, " must be in [-", kMaxTrackRangeM, ", ",
                                   kMaxTrackRangeM, "], got ", v));
  };
  // Compared as the filter compares them, in whole centimetres: a box
  // thinner than that would be a line.
  const auto ordered = [](absl::string_view axis, double lo, double hi) {
    if (FilterCentimetres(lo) < FilterCentimetres(hi)) return absl::OkStatus();
    return FieldError(
        absl::StrCat("region.", axis, "_max_m"),
        absl::StrCat("region.", axis, "_min_m (", lo,
                     ") must be at least a centimetre below region.", axis, "_max_m (", hi, ")"));
  };
  absl::Status s = bound("x_min_m", region->x_min_m());
  if (s.ok()) s = bound("x_max_m", region->x_max_m());
  if (s.ok()) s = bound("y_min_m", region->y_min_m());
  if (s.ok()) s = bound("y_max_m", region->y_max_m());
  if (s.ok()) s = ordered("x", region->x_min_m(), region->x_max_m());
  if (s.ok()) s = ordered("y", region->y_min_m(), region->y_max_m());
  return s;
}

absl::Status CheckGetTracks(const v1::GetTracksRequest& request) {
  RETURN_IF_ERROR(CheckFrame(request.frame()));
  return CheckTrackFilter(request.max_range_m(),
                          request.has_region() ? &request.region() : nullptr);
}

std::string LogSafeReason(const std::string& text) {
  std::string out = text.substr(0, kMaxReasonBytes);
  for (char& ch : out) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  }
  return out;
}

}  // namespace legd::rpc
