#include "drivers/mcap/recorded_scans.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/mcap/mcap_files.h"
#include "drivers/source/scan_message.h"
#include "legd/v1/perception_service.pb.h"
#include "mcap/reader.hpp"

namespace legd::mcap_replay {
namespace {

constexpr char kScanTopic[] = "/legd/scans";

}  // namespace

// One open file: its reader, the message view and where it stands.
struct RecordedScans::Cursor {
  mcap::McapReader reader;
  std::unique_ptr<mcap::LinearMessageView> view;
  std::optional<mcap::LinearMessageView::Iterator> at;
};

RecordedScans::RecordedScans(std::vector<std::string> files, std::string sensor)
    : files_(std::move(files)), sensor_(std::move(sensor)), sensor_chosen_(!sensor_.empty()) {}

RecordedScans::~RecordedScans() = default;

absl::StatusOr<std::unique_ptr<RecordedScans>> RecordedScans::Open(const std::string& path,
                                                                   std::string sensor) {
  ASSIGN_OR_RETURN(auto files, FindMcapRecording(path));
  std::unique_ptr<RecordedScans> r(new RecordedScans(std::move(files), std::move(sensor)));
  RETURN_IF_ERROR(r->OpenFile(0));
  return r;
}

absl::Status RecordedScans::OpenFile(size_t index) {
  file_ = index;
  message_ = 0;
  cursor_ = std::make_unique<Cursor>();
  const std::string& path = files_[index];
  if (const mcap::Status s = cursor_->reader.open(path); !s.ok()) {
    return absl::DataLossError(absl::StrCat(path, ": not a readable MCAP file: ", s.message));
  }
  auto noted = [this, path](const mcap::Status& problem) {
    problems_.push_back(absl::StrCat(path, ": ", problem.message));
  };
  cursor_->view = std::make_unique<mcap::LinearMessageView>(cursor_->reader.readMessages(noted));
  cursor_->at.emplace(cursor_->view->begin());
  return absl::OkStatus();
}

absl::StatusOr<std::optional<ScanFrame>> RecordedScans::Next() {
  for (;;) {
    if (*cursor_->at == cursor_->view->end()) {
      if (file_ + 1 >= files_.size()) return std::optional<ScanFrame>();
      RETURN_IF_ERROR(OpenFile(file_ + 1));
      continue;
    }
    const mcap::MessageView& m = **cursor_->at;
    ++message_;
    if (m.channel->topic != kScanTopic) {
      ++*cursor_->at;
      continue;
    }
    const std::string where = absl::StrCat(files_[file_], ": message ", message_, " (", kScanTopic,
                                           ", log time ", m.message.logTime, " ns)");
    v1::PublishScansRequest request;
    const bool parsed = m.schema != nullptr &&
                        m.schema->name == v1::Scan::descriptor()->full_name() &&
                        request.mutable_scan()->ParseFromArray(
                            m.message.data, static_cast<int>(m.message.dataSize));
    // Past this message before judging it: a caller may go on after an error.
    ++*cursor_->at;
    if (!parsed) return absl::DataLossError(absl::StrCat(where, " is not a legd.v1.Scan"));
    v1::Scan& scan = *request.mutable_scan();
    if (!sensor_chosen_) {
      sensor_ = scan.sensor();
      sensor_chosen_ = true;
    }
    if (scan.sensor() != sensor_) continue;
    if (!scan.has_acquisition_time())
      return absl::DataLossError(absl::StrCat(where, " has no acquisition_time"));
    if (scan.has_odometry_pose()) *request.mutable_odometry_pose() = scan.odometry_pose();
    auto made =
        source::ScanFrameFromMessage(request, scan.frame_id(), absl::UnixEpoch(), MonoTime());
    if (!made.ok()) return absl::DataLossError(absl::StrCat(where, ": ", made.status().message()));
    // A recording's frame: latency counts from when it is replayed, and
    // the daemon stamps its arrival.
    made->completed_time = absl::InfinitePast();
    made->arrival = MonoTime();
    return std::optional<ScanFrame>(std::move(*made));
  }
}

}  // namespace legd::mcap_replay
