#include "drivers/mcap/mcap_files.h"

#include <algorithm>
#include <filesystem>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace legd::mcap_replay {
namespace {

namespace fs = std::filesystem;

std::string Stem(const std::string& path) {
  return absl::EndsWith(path, ".mcap") ? path.substr(0, path.size() - 5) : path;
}

}  // namespace

std::string McapSplitPath(const std::string& path, uint64_t index) {
  return absl::StrCat(Stem(path), "_", index, ".mcap");
}

std::vector<std::string> McapRecordingFiles(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return {path};
  const fs::path stem(Stem(path));
  const fs::path dir = stem.has_parent_path() ? stem.parent_path() : fs::path(".");
  const std::string prefix = stem.filename().string() + "_";
  std::vector<std::pair<uint64_t, std::string>> splits;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string file_name = entry.path().filename().string();
    absl::string_view name = file_name;
    uint64_t index;
    if (entry.is_regular_file(ec) && absl::ConsumePrefix(&name, prefix) &&
        absl::ConsumeSuffix(&name, ".mcap") && absl::SimpleAtoi(name, &index) &&
        absl::StrCat(index) == name) {
      splits.emplace_back(index, entry.path().string());
    }
  }
  std::sort(splits.begin(), splits.end());
  std::vector<std::string> files;
  // The oldest splits may be gone (a disk budget), the rest run on.
  for (size_t k = 0; k < splits.size(); ++k) {
    if (k > 0 && splits[k].first != splits[k - 1].first + 1) break;
    files.push_back(splits[k].second);
  }
  return files;
}

absl::StatusOr<std::vector<std::string>> FindMcapRecording(const std::string& path) {
  std::vector<std::string> files = McapRecordingFiles(path);
  if (files.empty()) {
    return absl::NotFoundError(absl::StrCat("no recording at ", path, " (nor its splits ",
                                            McapSplitPath(path, 0), ", ...)"));
  }
  return files;
}

}  // namespace legd::mcap_replay
