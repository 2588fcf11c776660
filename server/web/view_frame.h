#pragma once

#include <optional>
#include <string>
#include <vector>

#include "legd/v1/config.pb.h"
#include "legd/v1/live_view.pb.h"
#include "server/evaluation/clear_mot.h"
#include "server/following/following_controller.h"
#include "server/following/following_listener.h"
#include "server/pipeline/perception_pipeline.h"
#include "server/rpc/frame_transform.h"

namespace legd::web {

// What the live view shows of one scan, gathered by the daemon.
struct ViewInputs {
  const LaserScan* scan = nullptr;
  // The scan's LiDAR: its name ("" with one), its frame, and where it sits on the base when it is
  // not the frame `sensor_pose` and the people are in (a robot with several LiDARs); unset: the
  // configured LiDAR's.
  std::string sensor;
  std::string scan_frame_id;
  std::optional<Rigid2> scan_on_base;
  // The other LiDARs' latest scans, drawn with this one.
  struct OtherScan {
    const LaserScan* scan = nullptr;
    uint64_t scan_sequence = 0;
    Rigid2 on_base;
    std::string sensor, frame_id;
  };
  std::vector<OtherScan> other_scans;
  uint64_t scan_sequence = 0;
  std::optional<Rigid2> sensor_pose;  // fixed frame
  const pipeline::PipelineOutput* out = nullptr;
  following::LockSnapshot lock;
  following::VelocitySetpoint setpoint;
  // Status panel.
  double scan_rate_hz = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  uint64_t dropped_frames = 0;
  std::vector<v1::ComponentStatus> components;
  std::optional<evaluation::MotSummary> mot;  // when the source has ground truth
  bool token_required = false;
};

// The view's frame (legd.v1.ViewFrame, docs/live-view.md), in the robot
// base frame: the scans with the cluster of each beam, and the clusters,
// tracks, lock and setpoint as the streams build them (rpc/frame_builders),
// with the status panel and the geometry to draw. Pure.
v1::ViewFrame BuildViewFrame(const ViewInputs& in, const rpc::FrameTransform& frames,
                             const v1::FollowingConfig& following);

// The frame as the page receives it: its proto JSON mapping, with the
// proto's field names and every scalar present.
std::string ViewFrameJson(const v1::ViewFrame& frame);

}  // namespace legd::web
