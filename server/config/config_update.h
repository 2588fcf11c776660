#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "google/protobuf/field_mask.pb.h"
#include "legd/v1/config.pb.h"

namespace legd::config {

// Daemon.UpdateConfig's rules, pure: which parts of the config may change
// while legd runs, and the running config with an update merged in,
// checked exactly as at start-up.
//
// What may change is what the daemon's parts read afresh at every scan or
// step: following (but the motion guard's setpoint timeout and the
// odometry's track width, fixed when the motion loop starts, and the
// start-only switches), tracker (but the local map's size and log-odds and
// the Kalman noises new tracks take), and perception's segmentation,
// shadow filter and detection resolution (the classifier and its model are
// ReloadModel's).
struct ConfigUpdate {
  v1::DaemonConfig config;         // the running config with the update merged in
  std::vector<std::string> paths;  // the update's paths, canonical
};

// `patch`'s fields at `mask`'s paths merged into `running` (a named field
// unset in `patch` returns to its default; a named message merges the
// fields set in it; a repeated field is replaced). Refusals are
// INVALID_ARGUMENT with a BadRequest (proto/status_details.h): the field
// "update_mask" for a path that is empty, unknown or may not change while
// legd runs, "config.<path>" for a value the start-up check refuses.
absl::StatusOr<ConfigUpdate> MergeConfigUpdate(const v1::DaemonConfig& running,
                                               const v1::DaemonConfig& patch,
                                               const google::protobuf::FieldMask& mask);

// The config's value at `path` as one line of text format, for logs
// ("max_linear_mps: 0.8"; a message's fields in braces).
std::string ValueText(const v1::DaemonConfig& config, const std::string& path);

}  // namespace legd::config
