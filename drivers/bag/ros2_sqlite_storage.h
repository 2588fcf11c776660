#pragma once

#include <set>
#include <string>

#include "absl/status/status.h"
#include "drivers/bag/ros2_record.h"

namespace legd::bag {

// Reads the messages of `topics` from one file of rosbag2's SQLite storage
// (sqlite3, a .db3 file: tables `topics` and `messages`, the same columns
// legd reads from Foxy to Jazzy) in recording order, through Debian's
// libsqlite3 opened read-only. A topic stored in another serialisation
// than CDR is an error; so is a file SQLite cannot read, naming it.
absl::Status ReadSqliteStorage(const std::string& path, const std::set<std::string>& topics,
                               const Ros2RecordCallback& on_record);

}  // namespace legd::bag
