#pragma once

#include <optional>
#include <string>
#include <vector>

#include "legd/v1/config.pb.h"
#include "nlohmann/json.hpp"
#include "server/evaluation/clear_mot.h"
#include "server/following/following_controller.h"
#include "server/following/following_listener.h"
#include "server/pipeline/perception_pipeline.h"
#include "server/rpc/frame_transform.h"

namespace legd::web {

// What the live view shows of one scan, gathered by the daemon.
struct ViewInputs {
  const LaserScan* scan = nullptr;
  // Where the scan's LiDAR sits on the base, when it is not the frame
  // `sensor_pose` and the people are in (a robot with several LiDARs).
  std::optional<Rigid2> scan_on_base;
  // The other LiDARs' latest scans, drawn with this one.
  std::vector<std::pair<const LaserScan*, Rigid2>> other_scans;
  uint64_t scan_sequence = 0;
  std::optional<Rigid2> sensor_pose;  // fixed frame
  const PipelineOutput* out = nullptr;
  following::LockSnapshot lock;
  following::VelocitySetpoint setpoint;
  // Status panel.
  double scan_rate_hz = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  uint64_t dropped_frames = 0;
  struct Component {
    std::string name, state, detail;
  };
  std::vector<Component> components;
  std::optional<evaluation::MotSummary> mot;  // when the source has ground truth
  bool token_required = false;
};

// The view's frame as JSON, in the robot base frame (docs/live-view.md):
// scan points with their cluster, clusters with scores, tracks, the lock
// with its gates, the setpoint, the status panel and the geometry to draw
// (safe distance, stop zone). Pure.
nlohmann::json BuildViewFrame(const ViewInputs& in, const rpc::FrameTransform& frames,
                              const v1::FollowingConfig& following);

}  // namespace legd::web
