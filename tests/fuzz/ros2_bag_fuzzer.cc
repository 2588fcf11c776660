// libFuzzer target: ROS 2 bags (drivers/bag, rosbag2). The input is tried
// as the CDR of every message type legd decodes, and as a whole bag file
// (SQLite or MCAP, as its first bytes say), as a damaged or foreign file
// would give it.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "drivers/bag/ros2_bag_reader.h"
#include "drivers/bag/ros2_messages.h"

namespace {

std::string TempPath() {
  static const std::string path = "/tmp/legd_ros2_bag_fuzzer_" + std::to_string(getpid()) + ".bag";
  return path;
}

void DecodeAll(absl::Span<const uint8_t> cdr) {
  (void)legd::bag::DecodeLaserScan(cdr);
  (void)legd::bag::DecodeOdometry(cdr);
  (void)legd::bag::DecodeTfMessage(cdr);
  (void)legd::bag::DecodePoseArray(cdr);
  (void)legd::bag::DecodePerson(cdr);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  DecodeAll(absl::MakeConstSpan(data, size));
  FILE* f = std::fopen(TempPath().c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  legd::bag::BagVisitor visitor;
  size_t scans = 0;
  visitor.on_scan = [&](const std::string&, absl::Time, const std::string&, legd::LaserScan s) {
    scans += s.ranges_m.size();
  };
  visitor.on_transforms = [&](const std::string&, absl::Time,
                              const std::vector<legd::bag::Transform2d>& t) { scans += t.size(); };
  (void)legd::bag::ReadRos2Bag(
      TempPath(), {"/scan", "/odom", "/tf", "/tf_static", "/poses", "/people"}, visitor);
  std::remove(TempPath().c_str());
  return 0;
}
