#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace legd::mcap_replay {

// A legd recording at PATH.mcap is written as split files PATH_0.mcap,
// PATH_1.mcap, ...: the name of split `index`.
std::string McapSplitPath(const std::string& path, uint64_t index);

// The files a recording path names, in order: the file itself when it
// exists, else its splits from the oldest still on disk (when_full
// DELETE_OLDEST removes the first ones) while they are numbered on.
// Empty when there is neither.
std::vector<std::string> McapRecordingFiles(const std::string& path);

// The recording's files, or NOT_FOUND naming the path and its first split.
absl::StatusOr<std::vector<std::string>> FindMcapRecording(const std::string& path);

}  // namespace legd::mcap_replay
