#include "drivers/bag/ros2_bag_files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <tuple>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd::bag {
namespace {

namespace fs = std::filesystem;

constexpr char kSqliteMagic[] = "SQLite format 3";  // and its NUL: 16 bytes
constexpr char kMcapMagic[] = "\x89MCAP0\r\n";

std::optional<Ros2BagFiles::Storage> StorageOf(const std::string& path) {
  char head[16] = {};
  std::ifstream in(path, std::ios::binary);
  if (!in.read(head, sizeof(head))) return std::nullopt;
  if (std::memcmp(head, kSqliteMagic, sizeof(kSqliteMagic)) == 0)
    return Ros2BagFiles::Storage::kSqlite3;
  if (std::memcmp(head, kMcapMagic, 8) == 0) return Ros2BagFiles::Storage::kMcap;
  return std::nullopt;
}

absl::StatusOr<Ros2BagFiles::File> BagFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    return absl::NotFoundError(absl::StrCat("no bag file ", path));
  auto storage = StorageOf(path);
  if (!storage) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": neither a rosbag2 SQLite (.db3) nor an MCAP file"));
  }
  return Ros2BagFiles::File{path, *storage};
}

std::string Scalar(const YAML::Node& info, const char* key) {
  const YAML::Node n = info[key];
  return n && n.IsScalar() ? n.as<std::string>() : std::string();
}

// metadata.yaml's rosbag2_bagfile_information (every version since Foxy
// lists relative_file_paths).
absl::StatusOr<Ros2BagFiles> FromMetadata(const fs::path& dir, const fs::path& metadata) {
  Ros2BagFiles out;
  try {
    const YAML::Node info = YAML::LoadFile(metadata.string())["rosbag2_bagfile_information"];
    if (!info || !info.IsMap()) {
      return absl::InvalidArgumentError(
          absl::StrCat(metadata.string(), ": no rosbag2_bagfile_information"));
    }
    const std::string mode = absl::AsciiStrToUpper(Scalar(info, "compression_mode"));
    const std::string format = Scalar(info, "compression_format");
    if (mode == "FILE") {
      return absl::InvalidArgumentError(
          absl::StrCat(dir.string(), ": compressed file by file (", format,
                       "); legd reads uncompressed or per-message compressed bags: `ros2 bag "
                       "convert` it first"));
    }
    if (mode == "MESSAGE") {
      if (format != "zstd") {
        return absl::InvalidArgumentError(
            absl::StrCat(dir.string(), ": messages compressed as '", format, "'; legd reads zstd"));
      }
      out.zstd_messages = true;
    } else if (!mode.empty() && mode != "NONE") {
      return absl::InvalidArgumentError(
          absl::StrCat(metadata.string(), ": unknown compression_mode '", mode, "'"));
    }
    const YAML::Node paths = info["relative_file_paths"];
    if (!paths || !paths.IsSequence() || paths.size() == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(metadata.string(), ": no relative_file_paths"));
    }
    for (const YAML::Node& p : paths) {
      const fs::path listed(p.as<std::string>());
      // Inside the bag's directory only.
      for (const fs::path& part : listed) {
        if (listed.is_absolute() || part == "..") {
          return absl::InvalidArgumentError(absl::StrCat(
              metadata.string(), " lists ", listed.string(), ", outside the bag's directory"));
        }
      }
      // Newer rosbag2 writes the file names; Foxy wrote them with the
      // bag's directory in front.
      std::error_code ec;
      fs::path file = dir / listed;
      if (!fs::exists(file, ec)) file = dir / listed.filename();
      auto f = BagFile(file.string());
      if (!f.ok())
        return absl::Status(
            f.status().code(),
            absl::StrCat(metadata.string(), " lists ", file.string(), ": ", f.status().message()));
      out.files.push_back(*f);
    }
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(metadata.string(), ": not a rosbag2 metadata file: ", e.what()));
  }
  return out;
}

// Without metadata.yaml: NAME_0.db3, NAME_1.db3, ... by their number.
absl::StatusOr<Ros2BagFiles> FromDirectory(const fs::path& dir) {
  std::vector<std::tuple<std::string, int64_t, std::string>> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    std::error_code kind;
    if (!it->is_regular_file(kind) || (p.extension() != ".db3" && p.extension() != ".mcap"))
      continue;
    const std::string stem = p.stem().string();
    const size_t cut = stem.find_last_of('_');
    int64_t number = -1;
    if (cut == std::string::npos || !absl::SimpleAtoi(stem.substr(cut + 1), &number)) number = -1;
    found.emplace_back(cut == std::string::npos ? stem : stem.substr(0, cut), number, p.string());
  }
  if (ec)
    return absl::NotFoundError(absl::StrCat("cannot list ", dir.string(), ": ", ec.message()));
  if (found.empty()) {
    return absl::NotFoundError(
        absl::StrCat(dir.string(), ": no metadata.yaml and no .db3 or .mcap file"));
  }
  std::sort(found.begin(), found.end());
  Ros2BagFiles out;
  for (const auto& [prefix, number, path] : found) {
    ASSIGN_OR_RETURN(auto f, BagFile(path));
    out.files.push_back(f);
  }
  return out;
}

}  // namespace

bool IsRos2Bag(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) || StorageOf(path).has_value();
}

absl::StatusOr<Ros2BagFiles> FindRos2BagFiles(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    ASSIGN_OR_RETURN(auto f, BagFile(path));
    return Ros2BagFiles{{f}, false};
  }
  const fs::path metadata = fs::path(path) / "metadata.yaml";
  if (fs::exists(metadata, ec)) return FromMetadata(path, metadata);
  return FromDirectory(path);
}

}  // namespace legd::bag
