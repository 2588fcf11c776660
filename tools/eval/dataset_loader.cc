#include "tools/eval/dataset_loader.h"

#include "absl/strings/match.h"
#include "base/status_macros.h"
#include "drivers/mcap/mcap_files.h"
#include "drivers/mcap/mcap_replay_source.h"
#include "drivers/mcap/recorded_scans.h"
#include "sim/sim_uri.h"
#include "tools/eval/sim_dataset.h"

namespace legd::eval {

namespace {

// A legd recording's scans (mcap://PATH[?sensor=NAME]): no annotations.
absl::StatusOr<bag::AnnotatedDataset> LoadRecording(const std::string& uri) {
  ASSIGN_OR_RETURN(auto recording, ParseRecordingUri(uri));
  ASSIGN_OR_RETURN(auto scans,
                   mcap_replay::RecordedScans::Open(recording.path(), recording.sensor()));
  bag::AnnotatedDataset d;
  d.path = recording.path();
  d.scan_topic = "/legd/scans";
  for (;;) {
    ASSIGN_OR_RETURN(auto next, scans->Next());
    if (!next.has_value()) break;
    d.has_odometry |= (next)->sensor_pose.has_value();
    d.frames.push_back(std::move(*next));
  }
  return d;
}

}  // namespace

absl::StatusOr<v1::McapSourceConfig> ParseRecordingUri(const std::string& uri) {
  v1::SourceConfig source;
  source::SourceRegistry kinds;
  RETURN_IF_ERROR(mcap_replay::RegisterMcapSource(&kinds));
  RETURN_IF_ERROR(kinds.ParseUri(uri, &source));
  if (auto files = mcap_replay::FindMcapRecording(source.mcap().path()); !files.ok())
    return files.status();
  return source.mcap();
}

absl::StatusOr<bag::AnnotatedDataset> LoadDataset(const std::string& uri) {
  if (absl::StartsWith(uri, "sim://")) {
    ASSIGN_OR_RETURN(auto sim, sim::LoadSimUri(uri));
    return SimulateDataset(sim);
  }
  if (absl::StartsWith(uri, "mcap://")) return LoadRecording(uri);
  ASSIGN_OR_RETURN(auto bag, bag::ParseBagUri(uri));
  return bag::LoadAnnotatedBag(bag.path, bag.topic);
}

}  // namespace legd::eval
