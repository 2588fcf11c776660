#include "drivers/bag/bag_reader.h"

#include <cmath>
#include <cstring>
#include <exception>

#include "absl/strings/str_cat.h"
#include "drivers/bag/ros2_bag_files.h"
#include "drivers/bag/ros2_bag_reader.h"
#include "geometry_msgs/PoseArray.h"
#include "nav_msgs/Odometry.h"
#include "rosbag/bag.h"
#include "rosbag/view.h"
#include "sensor_msgs/LaserScan.h"
#include "tf2_msgs/TFMessage.h"

namespace legd::bag {
namespace {

absl::Time ToAbsl(const ros::Time& t) {
  return absl::FromUnixSeconds(t.sec) + absl::Nanoseconds(t.nsec);
}

constexpr size_t kPersonBytes = 7 * 8 + 4;

}  // namespace

absl::Status ReadBag(const std::string& path, const std::vector<std::string>& topics,
                     const BagVisitor& visitor) {
  if (IsRos2Bag(path)) return ReadRos2Bag(path, topics, visitor);
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      const absl::Time t = ToAbsl(m.getTime());
      if (auto scan = m.instantiate<sensor_msgs::LaserScan>(); scan != nullptr) {
        if (!visitor.on_scan) continue;
        LaserScan s;
        s.sequence = scan->header.seq;
        s.acquisition_time = ToAbsl(scan->header.stamp);
        s.angle_min_rad = scan->angle_min;
        s.angle_increment_rad = scan->angle_increment;
        s.range_min_m = scan->range_min;
        s.range_max_m = scan->range_max;
        s.ranges_m.assign(scan->ranges.begin(), scan->ranges.end());
        s.intensities.assign(scan->intensities.begin(), scan->intensities.end());
        SetBeamTimes(scan->time_increment, &s);
        visitor.on_scan(m.getTopic(), t, scan->header.frame_id, std::move(s));
      } else if (auto poses = m.instantiate<geometry_msgs::PoseArray>(); poses != nullptr) {
        if (!visitor.on_pose_array) continue;
        std::vector<Position2d> out;
        out.reserve(poses->poses.size());
        for (const auto& p : poses->poses) out.push_back({p.position.x, p.position.y});
        visitor.on_pose_array(m.getTopic(), t, out);
      } else if (auto odom = m.instantiate<nav_msgs::Odometry>(); odom != nullptr) {
        if (!visitor.on_odometry) continue;
        const auto& p = odom->pose.pose;
        visitor.on_odometry(
            m.getTopic(), t, ToAbsl(odom->header.stamp),
            {p.position.x, p.position.y,
             QuaternionYaw(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w)});
      } else if (auto tf = m.instantiate<tf2_msgs::TFMessage>(); tf != nullptr) {
        if (!visitor.on_transforms) continue;
        std::vector<Transform2d> out;
        for (const auto& ts : tf->transforms) {
          const auto& q = ts.transform.rotation;
          out.push_back({ts.header.frame_id,
                         ts.child_frame_id,
                         ToAbsl(ts.header.stamp),
                         {ts.transform.translation.x, ts.transform.translation.y,
                          QuaternionYaw(q.x, q.y, q.z, q.w)}});
        }
        visitor.on_transforms(m.getTopic(), t, out);
      } else if (m.getDataType() == "leg_tracker/Person") {
        if (!visitor.on_person) continue;
        if (m.size() != kPersonBytes) {
          return absl::DataLossError(absl::StrCat(path, ": leg_tracker/Person of ", m.size(),
                                                  " bytes, expected ", kPersonBytes));
        }
        std::vector<uint8_t> buf(m.size());
        ros::serialization::OStream os(buf.data(), static_cast<uint32_t>(buf.size()));
        m.write(os);
        double pose[7];
        std::memcpy(pose, buf.data(), sizeof(pose));
        PersonRecord rec;
        std::memcpy(&rec.id, buf.data() + sizeof(pose), sizeof(rec.id));
        rec.x = pose[0];
        rec.y = pose[1];
        visitor.on_person(m.getTopic(), t, rec);
      } else {
        return absl::InvalidArgumentError(absl::StrCat(path, ": topic ", m.getTopic(),
                                                       " has unsupported type ", m.getDataType()));
      }
    }
    bag.close();
  } catch (const std::exception& e) {
    return absl::DataLossError(absl::StrCat("cannot read bag ", path, ": ", e.what()));
  }
  return absl::OkStatus();
}

}  // namespace legd::bag
