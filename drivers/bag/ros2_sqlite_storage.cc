#include "drivers/bag/ros2_sqlite_storage.h"

#include <sqlite3.h>

#include <map>
#include <memory>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd::bag {
namespace {

struct CloseDb {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct FinalizeStatement {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, CloseDb>;
using Statement = std::unique_ptr<sqlite3_stmt, FinalizeStatement>;

struct Topic {
  std::string name;
  std::string type;
};

absl::Status SqliteError(const std::string& path, sqlite3* db, const std::string& doing) {
  return absl::DataLossError(
      absl::StrCat(path, ": not a readable rosbag2 SQLite file (", doing, ": ",
                   db != nullptr ? sqlite3_errmsg(db) : "out of memory", ")"));
}

absl::StatusOr<Statement> Prepare(const std::string& path, sqlite3* db, const char* sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK) {
    sqlite3_finalize(raw);
    return SqliteError(path, db, sql);
  }
  return Statement(raw);
}

std::string Text(sqlite3_stmt* s, int column) {
  const unsigned char* t = sqlite3_column_text(s, column);
  return t == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(t));
}

// The chosen topics by their id, each checked to be CDR.
absl::StatusOr<std::map<int64_t, Topic>> ReadTopics(const std::string& path, sqlite3* db,
                                                    const std::set<std::string>& wanted) {
  ASSIGN_OR_RETURN(auto statement,
                   Prepare(path, db, "SELECT id, name, type, serialization_format FROM topics"));
  std::map<int64_t, Topic> topics;
  int rc;
  while ((rc = sqlite3_step(statement.get())) == SQLITE_ROW) {
    Topic t{Text(statement.get(), 1), Text(statement.get(), 2)};
    if (wanted.count(t.name) == 0) continue;
    const std::string format = Text(statement.get(), 3);
    if (format != "cdr") {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": topic ", t.name, " is stored as '", format, "', not CDR"));
    }
    topics.emplace(sqlite3_column_int64(statement.get(), 0), std::move(t));
  }
  if (rc != SQLITE_DONE) return SqliteError(path, db, "reading the topics");
  return topics;
}

}  // namespace

absl::Status ReadSqliteStorage(const std::string& path, const std::set<std::string>& topics,
                               const Ros2RecordCallback& on_record) {
  sqlite3* raw = nullptr;
  // Read-only and without creating: a wrong path must not leave an empty
  // database behind.
  const int opened = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Db db(raw);
  if (opened != SQLITE_OK) return SqliteError(path, db.get(), "opening");
  ASSIGN_OR_RETURN(auto chosen, ReadTopics(path, db.get(), topics));
  if (chosen.empty()) return absl::OkStatus();
  // rosbag2's own reader orders by timestamp; the id keeps messages
  // received in the same nanosecond in the order they were written.
  ASSIGN_OR_RETURN(
      auto statement,
      Prepare(path, db.get(),
              "SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id"));
  sqlite3_stmt* s = statement.get();
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    auto topic = chosen.find(sqlite3_column_int64(s, 1));
    if (topic == chosen.end()) continue;
    const void* blob = sqlite3_column_blob(s, 3);
    const int bytes = sqlite3_column_bytes(s, 3);
    Ros2Record record;
    record.topic = &topic->second.name;
    record.type = &topic->second.type;
    record.time_ns = sqlite3_column_int64(s, 2);
    record.number = static_cast<uint64_t>(sqlite3_column_int64(s, 0));
    record.data =
        absl::MakeConstSpan(static_cast<const uint8_t*>(blob), blob == nullptr ? 0 : bytes);
    RETURN_IF_ERROR(on_record(record));
  }
  if (rc != SQLITE_DONE) return SqliteError(path, db.get(), "reading the messages");
  return absl::OkStatus();
}

}  // namespace legd::bag
