#pragma once

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "legd/v1/config.pb.h"

namespace legd::config {

// A robot's LiDARs as source.sensors lists them. One LiDAR is the list of
// one: the whole source config's `lidar` at robot.sensor_* (a name of ""
// and robot.sensor_frame_id), so the daemon has one way to run them.
using SourceUriParser =
    std::function<absl::Status(const std::string& uri, v1::SourceConfig* source)>;

// Turns each sensor's lidar_uri into its typed kind with `parse` (the
// registry's, on a SourceConfig; empty: the URIs stay), fills an empty frame_id with
// "laser_NAME", and leaves source.lidar_uri empty when the sensors are
// listed and it was not given. INVALID_ARGUMENT naming
// source.sensors[i].FIELD.
absl::Status ResolveSensors(const SourceUriParser& parse, v1::DaemonConfig* config);

// The rules across sensors (after ResolveSensors and the schema's rules):
// not beside source.lidar_uri or `lidar`, nor beside a robot.sensor_*
// mounting; names (letters, digits, '_', '-') and frame ids unique; each
// with a source that is not none, a recording (bag, capture) or another
// sensor's device; at least one covering the stop zone; at most one fed by
// clients (ingest); simulated sensors all in one world (the same scenario
// and seed) and never beside real ones. Of sensors whose URIs were not
// parsed (no registry given) only the names, frames and stop zone are
// checked.
absl::Status CheckSensors(const v1::DaemonConfig& config);

// The sensors legd runs: source.sensors, or the one LiDAR of `lidar` as a
// sensor named "" at robot.sensor_* with robot.sensor_frame_id; empty for
// no LiDAR.
std::vector<v1::SensorConfig> SensorsOf(const v1::DaemonConfig& config);

}  // namespace legd::config
