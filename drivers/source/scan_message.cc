#include "drivers/source/scan_message.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "google/protobuf/util/time_util.h"

namespace legd::source {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view why) {
  return absl::InvalidArgumentError(absl::StrCat("scan.", field, ": ", why));
}

absl::Status CheckGeometry(const v1::Scan& s) {
  const size_t n = static_cast<size_t>(s.ranges_m_size());
  if (n == 0 || n > kMaxIngestBeams) {
    return Invalid("ranges_m", absl::StrCat(n, " beams; want 1..", kMaxIngestBeams));
  }
  if (!std::isfinite(s.angle_min_rad()) || std::abs(s.angle_min_rad()) > 2 * M_PI) {
    return Invalid("angle_min_rad",
                   absl::StrCat(s.angle_min_rad(), " is not an angle in [-2 pi, 2 pi]"));
  }
  // Beams counter-clockwise (as the Scan stream has them), no finer than
  // 1e-5 rad: a vanishing or negative increment would make segmentation
  // quadratic in the beams.
  const double inc = s.angle_increment_rad();
  if (!(inc >= kMinIngestIncrementRad && inc <= 2 * M_PI)) {
    return Invalid("angle_increment_rad", absl::StrCat(inc, " rad; want [", kMinIngestIncrementRad,
                                                       ", 2 pi] (beams counter-clockwise)"));
  }
  if (inc * static_cast<double>(n - 1) > 2 * M_PI + 1e-6) {
    return Invalid("angle_increment_rad",
                   absl::StrCat(n, " beams of ", inc, " rad span more than a turn"));
  }
  if (!(s.range_min_m() >= 0 && s.range_min_m() < kMaxIngestRangeM)) {
    return Invalid("range_min_m",
                   absl::StrCat(s.range_min_m(), " m; want [0, ", kMaxIngestRangeM, ")"));
  }
  if (!(s.range_max_m() > s.range_min_m() && s.range_max_m() <= kMaxIngestRangeM)) {
    return Invalid("range_max_m",
                   absl::StrCat(s.range_max_m(), " m; want (range_min_m, ", kMaxIngestRangeM, "]"));
  }
  if (s.intensities_size() != 0 && static_cast<size_t>(s.intensities_size()) != n) {
    return Invalid("intensities", absl::StrCat(s.intensities_size(), " values for ", n,
                                               " beams; want none or one per beam"));
  }
  if (!(s.scan_duration_s() >= 0 && s.scan_duration_s() <= kMaxIngestScanDurationS)) {
    return Invalid("scan_duration_s", absl::StrCat(s.scan_duration_s(), " s; want [0, ",
                                                   kMaxIngestScanDurationS, "]"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ScanFrame> ScanFrameFromMessage(const v1::PublishScansRequest& request,
                                               absl::string_view sensor_frame_id,
                                               absl::Time received_wall, MonoTime received) {
  const v1::Scan& s = request.scan();
  RETURN_IF_ERROR(CheckGeometry(s));
  if (!s.frame_id().empty() && s.frame_id() != sensor_frame_id) {
    return Invalid("frame_id", absl::StrCat("'", s.frame_id(), "' is not this robot's sensor ('",
                                            sensor_frame_id, "', robot.sensor_frame_id)"));
  }
  ScanFrame f;
  LaserScan& scan = f.scan;
  if (s.has_acquisition_time()) {
    using google::protobuf::util::TimeUtil;
    const auto& t = s.acquisition_time();
    if (t.seconds() < TimeUtil::kTimestampMinSeconds ||
        t.seconds() > TimeUtil::kTimestampMaxSeconds || t.nanos() < 0 || t.nanos() > 999999999) {
      return Invalid("acquisition_time",
                     "not a valid timestamp (years 1..9999, nanos 0..999999999)");
    }
    scan.acquisition_time = absl::FromUnixSeconds(s.acquisition_time().seconds()) +
                            absl::Nanoseconds(s.acquisition_time().nanos());
  } else {
    scan.acquisition_time = received_wall;
  }
  if (request.has_odometry_pose()) {
    const v1::SensorPose& p = request.odometry_pose();
    // Bounded, so positions in the odometry frame keep their precision.
    if (!(std::abs(p.x_m()) <= kMaxIngestPoseM && std::abs(p.y_m()) <= kMaxIngestPoseM &&
          std::abs(p.yaw_rad()) <= kMaxIngestYawRad)) {
      return absl::InvalidArgumentError(absl::StrCat("odometry_pose: x_m and y_m must be within ",
                                                     kMaxIngestPoseM, " m and yaw_rad within ",
                                                     kMaxIngestYawRad, " rad"));
    }
    f.sensor_pose = Rigid2{p.x_m(), p.y_m(), p.yaw_rad()};
  }
  scan.sequence = s.scan_number();
  scan.angle_min_rad = s.angle_min_rad();
  scan.angle_increment_rad = s.angle_increment_rad();
  scan.range_min_m = s.range_min_m();
  scan.range_max_m = s.range_max_m();
  scan.ranges_m.assign(s.ranges_m().begin(), s.ranges_m().end());
  scan.intensities.assign(s.intensities().begin(), s.intensities().end());
  const size_t n = scan.ranges_m.size();
  if (s.scan_duration_s() > 0 && n > 1) {
    scan.beam_time_offset_s.resize(n);
    for (size_t i = 0; i < n; ++i) {
      scan.beam_time_offset_s[i] = static_cast<float>(s.scan_duration_s() * static_cast<double>(i) /
                                                      static_cast<double>(n - 1));
    }
  }
  f.bag_time = scan.acquisition_time;
  // Latency counts from the last beam when the feeder dated the scan;
  // otherwise from its arrival (InfinitePast, as for recordings).
  if (s.has_acquisition_time())
    f.completed_time = scan.acquisition_time + absl::Seconds(s.scan_duration_s());
  f.arrival = received;
  return f;
}

}  // namespace legd::source
