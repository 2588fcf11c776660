#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "base/scan_frame.h"

namespace mcap {
class McapReader;
struct LinearMessageView;
}  // namespace mcap

namespace legd::mcap_replay {

// The scans of a legd recording (its /legd/scans channel, legd.v1.Scan
// with the odometry pose each was tracked with), one at a time in file
// order across its split files, so an hour of recording replays without
// loading it whole. A file cut short (the daemon was killed) is read to its
// last complete chunk and the cut noted in problems(). Each message goes
// through the same checks as a scan fed to Perception.PublishScans.
class RecordedScans {
 public:
  // `path`: PATH.mcap, a file or the recording's splits (McapRecordingFiles).
  // `sensor`: on a robot with several LiDARs, whose scans (empty: the first
  // scan's). NOT_FOUND when the path names no file.
  static absl::StatusOr<std::unique_ptr<RecordedScans>> Open(const std::string& path,
                                                             std::string sensor = "");
  ~RecordedScans();

  // The next scan as a frame (a recording's: no arrival or completion time
  // of its own), nullopt after the last. DATA_LOSS naming the file and the
  // message for a file that is not MCAP or a message that is not a usable
  // scan.
  absl::StatusOr<std::optional<ScanFrame>> Next();

  const std::vector<std::string>& files() const { return files_; }
  // What the reader noted on the way (a file's truncated end), one line each.
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  struct Cursor;
  RecordedScans(std::vector<std::string> files, std::string sensor);
  absl::Status OpenFile(size_t index);

  const std::vector<std::string> files_;
  std::string sensor_;
  bool sensor_chosen_;
  size_t file_ = 0;
  uint64_t message_ = 0;  // in the current file, for errors
  std::unique_ptr<Cursor> cursor_;
  std::vector<std::string> problems_;
};

}  // namespace legd::mcap_replay
