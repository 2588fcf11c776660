#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace legd::bag {

// The files of a rosbag2 recording and how its messages are stored.
struct Ros2BagFiles {
  enum class Storage { kSqlite3, kMcap };
  struct File {
    std::string path;
    Storage storage = Storage::kSqlite3;
  };
  std::vector<File> files;  // in recording order
  // compression_mode MESSAGE: each message is a zstd frame of its own.
  bool zstd_messages = false;
};

// Whether `path` is a rosbag2 recording: a directory (holding
// metadata.yaml or .db3/.mcap files), a SQLite file or an MCAP file, told
// apart from a ROS 1 bag by its first bytes.
bool IsRos2Bag(const std::string& path);

// The files of the recording at `path`: a bag directory's files as its
// metadata.yaml lists them (read with yaml-cpp), or, without one (lost
// or never written after a crash), its .db3 and .mcap files by their split
// number; a single .db3 or .mcap file on its own. Each file's storage is
// told by its first bytes. A recording compressed per file is refused with
// how to convert it; NOT_FOUND when there is no bag there.
absl::StatusOr<Ros2BagFiles> FindRos2BagFiles(const std::string& path);

}  // namespace legd::bag
