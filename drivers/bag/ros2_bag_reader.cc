#include "drivers/bag/ros2_bag_reader.h"

#include <zstd.h>

#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/bag/ros2_bag_files.h"
#include "drivers/bag/ros2_mcap_storage.h"
#include "drivers/bag/ros2_messages.h"
#include "drivers/bag/ros2_sqlite_storage.h"

namespace legd::bag {
namespace {

// A message decompressed may be no larger than this (a scan of 100 000
// beams with intensities is 0.8 MB).
constexpr unsigned long long kMaxMessageBytes = 64ull << 20;

absl::Time BagTime(int64_t ns) { return absl::FromUnixNanos(ns); }

// Decodes records into the visitor, one bag file at a time.
class Ros2Decoder {
 public:
  explicit Ros2Decoder(const BagVisitor& visitor) : visitor_(visitor) {}

  absl::Status Record(const std::string& file, const Ros2Record& r,
                      absl::Span<const uint8_t> data) {
    absl::Status st = Dispatch(r, data);
    if (st.ok()) return st;
    return absl::Status(
        st.code(), absl::StrCat(file, ": message ", r.number, " (", *r.topic, ", ", *r.type,
                                ", at ", absl::FormatTime(BagTime(r.time_ns), absl::UTCTimeZone()),
                                "): ", st.message()));
  }

 private:
  absl::Status Dispatch(const Ros2Record& r, absl::Span<const uint8_t> data) {
    const std::string& type = *r.type;
    const absl::Time t = BagTime(r.time_ns);
    if (type == "sensor_msgs/msg/LaserScan") {
      ASSIGN_OR_RETURN(auto m, DecodeLaserScan(data));
      m.scan.sequence = scans_of_topic_[*r.topic]++;
      if (visitor_.on_scan) visitor_.on_scan(*r.topic, t, m.frame_id, std::move(m.scan));
    } else if (type == "nav_msgs/msg/Odometry") {
      ASSIGN_OR_RETURN(auto m, DecodeOdometry(data));
      if (visitor_.on_odometry) visitor_.on_odometry(*r.topic, t, m.stamp, m.pose);
    } else if (type == "tf2_msgs/msg/TFMessage") {
      ASSIGN_OR_RETURN(auto m, DecodeTfMessage(data));
      if (visitor_.on_transforms) visitor_.on_transforms(*r.topic, t, m);
    } else if (type == "geometry_msgs/msg/PoseArray") {
      ASSIGN_OR_RETURN(auto m, DecodePoseArray(data));
      if (visitor_.on_pose_array) visitor_.on_pose_array(*r.topic, t, m);
    } else if (type == "leg_tracker/msg/Person") {
      ASSIGN_OR_RETURN(auto m, DecodePerson(data));
      if (visitor_.on_person) visitor_.on_person(*r.topic, t, m);
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat("topic ", *r.topic, " has unsupported type ", type));
    }
    return absl::OkStatus();
  }

  const BagVisitor& visitor_;
  std::map<std::string, uint64_t> scans_of_topic_;
};

// One zstd frame (rosbag2's per-message compression) into `out`.
absl::Status Decompress(absl::Span<const uint8_t> frame, std::vector<uint8_t>* out) {
  const unsigned long long size = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN ||
      size > kMaxMessageBytes) {
    return absl::DataLossError("not a zstd frame with its size (compression_mode MESSAGE)");
  }
  out->resize(size);
  const size_t got = ZSTD_decompress(out->data(), out->size(), frame.data(), frame.size());
  if (ZSTD_isError(got) || got != size) {
    return absl::DataLossError(
        absl::StrCat("zstd: ", ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short frame"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ReadRos2Bag(const std::string& path, const std::vector<std::string>& topics,
                         const BagVisitor& visitor) {
  ASSIGN_OR_RETURN(auto bag, FindRos2BagFiles(path));
  const std::set<std::string> wanted(topics.begin(), topics.end());
  Ros2Decoder decoder(visitor);
  std::vector<uint8_t> plain;
  for (const Ros2BagFiles::File& file : bag.files) {
    auto on_record = [&](const Ros2Record& r) -> absl::Status {
      if (!bag.zstd_messages) return decoder.Record(file.path, r, r.data);
      if (absl::Status st = Decompress(r.data, &plain); !st.ok()) {
        return absl::DataLossError(
            absl::StrCat(file.path, ": message ", r.number, " (", *r.topic, "): ", st.message()));
      }
      return decoder.Record(file.path, r, plain);
    };
    const absl::Status read = file.storage == Ros2BagFiles::Storage::kMcap
                                  ? ReadMcapStorage(file.path, wanted, on_record)
                                  : ReadSqliteStorage(file.path, wanted, on_record);
    if (!read.ok()) return read;
  }
  return absl::OkStatus();
}

}  // namespace legd::bag
