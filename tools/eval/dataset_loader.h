#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "drivers/bag/annotated_bag.h"
#include "legd/v1/sources.pb.h"

namespace legd::eval {

// The scans of a dataset URI as one annotated dataset: sim://SCENARIO[?...]
// simulated for its duration (sim_dataset.h), or bag://PATH[?topic=] (a bare
// path too) read whole (any ROS 1 bag with a LaserScan topic; the
// leg_tracker_benchmarks' annotations when it has them), or
// mcap://PATH.mcap[?sensor=] (a legd recording's scans and odometry, not
// annotated).
absl::StatusOr<bag::AnnotatedDataset> LoadDataset(const std::string& uri);

// An mcap:// dataset URI as the mcap source's options (its path, sensor),
// parsed as legd --lidar parses it; NOT_FOUND when no recording is there.
absl::StatusOr<v1::McapSourceConfig> ParseRecordingUri(const std::string& uri);

}  // namespace legd::eval
