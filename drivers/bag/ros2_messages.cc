#include "drivers/bag/ros2_messages.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/bag/cdr_reader.h"

namespace legd::bag {
namespace {

// As many beams as legd takes from a client (kMaxBeams).
constexpr size_t kMaxBeams = 100000;

// builtin_interfaces/msg/Time.
absl::Time ReadTime(CdrReader& in) {
  const int32_t sec = in.I32("header.stamp.sec");
  const uint32_t nanosec = in.U32("header.stamp.nanosec");
  return absl::FromUnixSeconds(sec) + absl::Nanoseconds(nanosec);
}

// geometry_msgs/msg/Pose (or a Transform: a Vector3 and a Quaternion, the
// same seven float64) on the plane.
Pose2d ReadPose(CdrReader& in) {
  Pose2d p;
  p.x = in.F64("position.x");
  p.y = in.F64("position.y");
  (void)in.F64("position.z");
  const double qx = in.F64("orientation.x"), qy = in.F64("orientation.y");
  const double qz = in.F64("orientation.z"), qw = in.F64("orientation.w");
  p.yaw = QuaternionYaw(qx, qy, qz, qw);
  return p;
}

absl::Status Finish(const CdrReader& in, const char* type) {
  if (in.ok()) return absl::OkStatus();
  return absl::DataLossError(absl::StrCat(type, ": ", in.status().message()));
}

absl::Status Bad(const char* type, const std::string& problem) {
  return absl::DataLossError(absl::StrCat(type, ": ", problem));
}

}  // namespace

absl::StatusOr<Ros2LaserScan> DecodeLaserScan(absl::Span<const uint8_t> cdr) {
  constexpr char kType[] = "sensor_msgs/msg/LaserScan";
  CdrReader in(cdr);
  Ros2LaserScan out;
  LaserScan& s = out.scan;
  s.acquisition_time = ReadTime(in);
  out.frame_id = in.String("header.frame_id");
  s.angle_min_rad = in.F32("angle_min");
  (void)in.F32("angle_max");
  s.angle_increment_rad = in.F32("angle_increment");
  const float time_increment = in.F32("time_increment");
  (void)in.F32("scan_time");
  s.range_min_m = in.F32("range_min");
  s.range_max_m = in.F32("range_max");
  s.ranges_m.resize(in.SequenceLength("ranges", sizeof(float)));
  in.F32Array("ranges", s.ranges_m.size(), s.ranges_m.data());
  s.intensities.resize(in.SequenceLength("intensities", sizeof(float)));
  in.F32Array("intensities", s.intensities.size(), s.intensities.data());
  RETURN_IF_ERROR(Finish(in, kType));
  if (s.ranges_m.size() > kMaxBeams) {
    return Bad(kType, absl::StrCat(s.ranges_m.size(), " ranges; legd takes at most ", kMaxBeams));
  }
  if (!s.intensities.empty() && s.intensities.size() != s.ranges_m.size()) {
    return Bad(kType, absl::StrCat(s.intensities.size(), " intensities for ", s.ranges_m.size(),
                                   " ranges; want none or one per range"));
  }
  if (!std::isfinite(s.angle_min_rad) || !std::isfinite(s.angle_increment_rad) ||
      !std::isfinite(time_increment) || std::isnan(s.range_min_m) || std::isnan(s.range_max_m)) {
    return Bad(
        kType,
        "angle_min, angle_increment, time_increment, range_min and range_max must be numbers");
  }
  SetBeamTimes(time_increment, &s);
  return out;
}

absl::StatusOr<Ros2Odometry> DecodeOdometry(absl::Span<const uint8_t> cdr) {
  CdrReader in(cdr);
  Ros2Odometry out;
  out.stamp = ReadTime(in);
  (void)in.String("header.frame_id");
  (void)in.String("child_frame_id");
  out.pose = ReadPose(in);
  in.SkipF64("pose.covariance", 36);
  in.SkipF64("twist.twist", 6);
  in.SkipF64("twist.covariance", 36);
  RETURN_IF_ERROR(Finish(in, "nav_msgs/msg/Odometry"));
  return out;
}

absl::StatusOr<std::vector<Transform2d>> DecodeTfMessage(absl::Span<const uint8_t> cdr) {
  // The smallest TransformStamped: an 8-byte stamp, two empty strings
  // (4 bytes each) and seven float64.
  constexpr size_t kMinTransformBytes = 8 + 4 + 4 + 7 * 8;
  CdrReader in(cdr);
  std::vector<Transform2d> out(in.SequenceLength("transforms", kMinTransformBytes));
  for (Transform2d& t : out) {
    t.stamp = ReadTime(in);
    t.parent_frame = in.String("transforms.header.frame_id");
    t.child_frame = in.String("transforms.child_frame_id");
    t.pose = ReadPose(in);
    if (!in.ok()) break;
  }
  RETURN_IF_ERROR(Finish(in, "tf2_msgs/msg/TFMessage"));
  return out;
}

absl::StatusOr<std::vector<Position2d>> DecodePoseArray(absl::Span<const uint8_t> cdr) {
  CdrReader in(cdr);
  (void)ReadTime(in);
  (void)in.String("header.frame_id");
  std::vector<Position2d> out(in.SequenceLength("poses", 7 * sizeof(double)));
  for (Position2d& p : out) {
    const Pose2d pose = ReadPose(in);
    p = {pose.x, pose.y};
    if (!in.ok()) break;
  }
  RETURN_IF_ERROR(Finish(in, "geometry_msgs/msg/PoseArray"));
  return out;
}

absl::StatusOr<PersonRecord> DecodePerson(absl::Span<const uint8_t> cdr) {
  CdrReader in(cdr);
  PersonRecord out;
  out.x = in.F64("pose.position.x");
  out.y = in.F64("pose.position.y");
  in.SkipF64("pose (z and orientation)", 5);
  out.id = in.U32("id");
  RETURN_IF_ERROR(Finish(in, "leg_tracker/msg/Person"));
  return out;
}

}  // namespace legd::bag
