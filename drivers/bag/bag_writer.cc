#include "drivers/bag/bag_writer.h"

#include <cmath>
#include <exception>

#include "absl/strings/str_cat.h"
#include "geometry_msgs/Pose.h"
#include "nav_msgs/Odometry.h"
#include "rosbag/bag.h"
#include "sensor_msgs/LaserScan.h"
#include "tf2_msgs/TFMessage.h"

// leg_tracker/Person (geometry_msgs/Pose pose, uint32 id; no header), with
// the md5sum and definition its bags carry, so ROS tools accept the type.
namespace legd::bag {
struct PersonMsg {
  geometry_msgs::Pose pose;
  uint32_t id = 0;
};
}  // namespace legd::bag

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<legd::bag::PersonMsg> {
  static const char* value() { return "4f334171b5664340c323a1982b554a22"; }
  static const char* value(const legd::bag::PersonMsg&) { return value(); }
};
template <>
struct DataType<legd::bag::PersonMsg> {
  static const char* value() { return "leg_tracker/Person"; }
  static const char* value(const legd::bag::PersonMsg&) { return value(); }
};
template <>
struct Definition<legd::bag::PersonMsg> {
  static const char* value() {
    static const std::string def =
        std::string(
            "# Pose of a person\ngeometry_msgs/Pose pose\nuint32 id\n\n\n"
            "================================================================================\n"
            "MSG: geometry_msgs/Pose\n") +
        Definition<geometry_msgs::Pose>::value();
    return def.c_str();
  }
  static const char* value(const legd::bag::PersonMsg&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<legd::bag::PersonMsg> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.pose);
    stream.next(m.id);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
}  // namespace serialization
}  // namespace ros

namespace legd::bag {
namespace {

ros::Time ToRos(absl::Time t, double offset_s) {
  return ros::Time(absl::ToDoubleSeconds(t - absl::UnixEpoch()) + offset_s);
}

}  // namespace

AnnotatedBagWriter::AnnotatedBagWriter(std::string path, double scan_period_s)
    : path_(std::move(path)), scan_period_s_(scan_period_s) {}

AnnotatedBagWriter::~AnnotatedBagWriter() { (void)Close(); }

absl::StatusOr<std::unique_ptr<AnnotatedBagWriter>> AnnotatedBagWriter::Open(
    const std::string& path, double scan_period_s) {
  std::unique_ptr<AnnotatedBagWriter> w(new AnnotatedBagWriter(path, scan_period_s));
  try {
    w->bag_ = std::make_unique<rosbag::Bag>();
    w->bag_->open(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    return absl::PermissionDeniedError(absl::StrCat("cannot write bag ", path, ": ", e.what()));
  }
  return w;
}

absl::Status AnnotatedBagWriter::Write(const ScanFrame& f) {
  if (bag_ == nullptr) return absl::FailedPreconditionError(absl::StrCat(path_, " is closed"));
  try {
    if (!wrote_tf_) {
      // ROS time must be positive; simulated runs start at t = 0, so the
      // whole bag is shifted by one second then.
      offset_s_ = f.scan.acquisition_time < absl::UnixEpoch() + absl::Seconds(1) ? 1.0 : 0.0;
    }
    const ros::Time t = ToRos(f.scan.acquisition_time, offset_s_);
    if (!wrote_tf_) {
      tf2_msgs::TFMessage tf;
      geometry_msgs::TransformStamped ts;
      ts.header.stamp = t;
      ts.header.frame_id = "base_link";
      ts.child_frame_id = "laser";
      ts.transform.rotation.w = 1;
      tf.transforms.push_back(ts);
      bag_->write("/tf", t, tf);
      wrote_tf_ = true;
    }
    if (f.sensor_pose) {
      nav_msgs::Odometry o;
      o.header.seq = seq_;
      o.header.stamp = t;
      o.header.frame_id = "odom";
      o.child_frame_id = "base_link";
      o.pose.pose.position.x = f.sensor_pose->x;
      o.pose.pose.position.y = f.sensor_pose->y;
      o.pose.pose.orientation.z = std::sin(f.sensor_pose->yaw / 2);
      o.pose.pose.orientation.w = std::cos(f.sensor_pose->yaw / 2);
      bag_->write("/odom", t, o);
    }
    sensor_msgs::LaserScan s;
    s.header.seq = seq_++;
    s.header.stamp = t;
    s.header.frame_id = "laser";
    const size_t n = f.scan.ranges_m.size();
    s.angle_min = static_cast<float>(f.scan.angle_min_rad);
    s.angle_increment = static_cast<float>(f.scan.angle_increment_rad);
    s.angle_max =
        static_cast<float>(f.scan.angle_min_rad + (n > 0 ? n - 1 : 0) * f.scan.angle_increment_rad);
    s.scan_time = static_cast<float>(scan_period_s_);
    s.time_increment = n > 0 ? static_cast<float>(scan_period_s_ / n) : 0.0f;
    s.range_min = static_cast<float>(f.scan.range_min_m);
    s.range_max = static_cast<float>(f.scan.range_max_m);
    s.ranges = f.scan.ranges_m;
    s.intensities = f.scan.intensities;
    bag_->write("/scan", t, s);
    // The annotation tool stamps a scan's people between it and the next scan.
    const ros::Time gt_time = t + ros::Duration(scan_period_s_ / 2);
    for (const auto& p : f.ground_truth) {
      PersonMsg m;
      m.pose.position.x = p.x;
      m.pose.position.y = p.y;
      m.id = static_cast<uint32_t>(p.id);
      bag_->write("/ground_truth_people_tracks", gt_time, m);
    }
  } catch (const std::exception& e) {
    return absl::DataLossError(absl::StrCat("writing bag ", path_, ": ", e.what()));
  }
  return absl::OkStatus();
}

absl::Status AnnotatedBagWriter::Close() {
  if (bag_ == nullptr) return absl::OkStatus();
  try {
    bag_->close();
  } catch (const std::exception& e) {
    bag_.reset();
    return absl::DataLossError(absl::StrCat("closing bag ", path_, ": ", e.what()));
  }
  bag_.reset();
  return absl::OkStatus();
}

}  // namespace legd::bag
