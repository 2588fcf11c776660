#include "drivers/bag/bag_reader.h"

#include <exception>

#include "absl/strings/str_cat.h"
#include "geometry_msgs/PoseArray.h"
#include "rosbag/bag.h"
#include "rosbag/view.h"
#include "sensor_msgs/LaserScan.h"

namespace legd::drivers {
namespace {

absl::Time ToAbsl(const ros::Time& t) {
  return absl::FromUnixSeconds(t.sec) + absl::Nanoseconds(t.nsec);
}

}  // namespace

absl::Status ReadBag(const std::string& path, const std::vector<std::string>& topics,
                     const BagVisitor& visitor) {
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      const absl::Time t = ToAbsl(m.getTime());
      if (auto scan = m.instantiate<sensor_msgs::LaserScan>(); scan != nullptr) {
        if (!visitor.on_scan) continue;
        perception::LaserScan s;
        s.sequence = scan->header.seq;
        s.acquisition_time = ToAbsl(scan->header.stamp);
        s.angle_min_rad = scan->angle_min;
        s.angle_increment_rad = scan->angle_increment;
        s.range_min_m = scan->range_min;
        s.range_max_m = scan->range_max;
        s.ranges_m.assign(scan->ranges.begin(), scan->ranges.end());
        s.intensities.assign(scan->intensities.begin(), scan->intensities.end());
        if (scan->time_increment != 0) {
          s.beam_time_offset_s.resize(s.ranges_m.size());
          for (size_t i = 0; i < s.ranges_m.size(); ++i) {
            s.beam_time_offset_s[i] = static_cast<float>(i * scan->time_increment);
          }
        }
        visitor.on_scan(m.getTopic(), t, scan->header.frame_id, std::move(s));
      } else if (auto poses = m.instantiate<geometry_msgs::PoseArray>(); poses != nullptr) {
        if (!visitor.on_pose_array) continue;
        std::vector<Position2d> out;
        out.reserve(poses->poses.size());
        for (const auto& p : poses->poses) out.push_back({p.position.x, p.position.y});
        visitor.on_pose_array(m.getTopic(), t, out);
      } else {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ": topic ", m.getTopic(), " has unsupported type ", m.getDataType()));
      }
    }
    bag.close();
  } catch (const std::exception& e) {
    return absl::DataLossError(absl::StrCat("cannot read bag ", path, ": ", e.what()));
  }
  return absl::OkStatus();
}

}  // namespace legd::drivers
