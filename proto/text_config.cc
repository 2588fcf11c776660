#include "proto/text_config.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"

namespace legd {
namespace {

// Fields renamed to the API's one time suffix (`_s`), named in the error a
// config that still sets the old name gets.
constexpr std::pair<const char*, const char*> kRenamed[] = {
    {"keepalive_time_seconds", "keepalive_time_s"},
    {"keepalive_timeout_seconds", "keepalive_timeout_s"},
    {"keepalive_min_client_interval_seconds", "keepalive_min_client_interval_s"},
    {"shutdown_deadline_seconds", "shutdown_deadline_s"},
    {"period_seconds", "period_s"},
    {"duration_seconds", "duration_s"},
};

std::string WithRenameHint(const std::string& message) {
  for (const auto& [old_name, new_name] : kRenamed) {
    if (absl::StrContains(message, absl::StrCat("no field named \"", old_name, "\""))) {
      return absl::StrCat(message, " (it is now ", new_name, ")");
    }
  }
  return message;
}

// Collects every parser complaint with its position, so the user sees the
// field that is wrong and where, not just "parse failed".
class CollectingErrors final : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectingErrors(absl::string_view source) : source_(source) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    // The parser counts from zero; editors count from one.
    errors_.push_back(
        absl::StrCat(source_, ":", line + 1, ":", column + 1, ": ", WithRenameHint(message)));
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column,
                  const std::string& message) override {
    AddError(line, column, message);
  }
  std::string Joined() const { return absl::StrJoin(errors_, "; "); }
  bool empty() const { return errors_.empty(); }

 private:
  std::string source_;
  std::vector<std::string> errors_;
};

}  // namespace

absl::Status ParseTextConfig(absl::string_view text, absl::string_view source,
                             google::protobuf::Message* message) {
  CollectingErrors errors(source);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  // Unknown fields and extensions stay errors (the default); say it anyway so
  // nobody "fixes" a typo report by relaxing the parser.
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  if (!parser.ParseFromString(std::string(text), message)) {
    return absl::InvalidArgumentError(errors.empty() ? absl::StrCat(source, ": cannot parse config")
                                                     : errors.Joined());
  }
  // Warnings (e.g. deprecated fields) are treated as errors in a config file.
  if (!errors.empty()) return absl::InvalidArgumentError(errors.Joined());
  return absl::OkStatus();
}

absl::Status LoadTextConfigFile(const std::string& path, google::protobuf::Message* message) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    const std::string why =
        absl::StrCat("cannot read config file '", path, "': ", std::strerror(err));
    if (err == EACCES) return absl::PermissionDeniedError(why);
    return absl::NotFoundError(why);
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseTextConfig(text.str(), path, message);
}

}  // namespace legd
