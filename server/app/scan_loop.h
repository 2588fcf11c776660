#pragma once

#include <cstddef>
#include <cstdint>

#include "base/clock.h"
#include "base/mutex.h"
#include "base/scan_frame.h"
#include "legd/v1/config.pb.h"
#include "legd/v1/following.pb.h"
#include "server/app/following_runner.h"
#include "server/app/scan_processor.h"
#include "server/daemon/component_registry.h"
#include "server/pipeline/sensor_rig.h"
#include "server/rpc/frame_transform.h"
#include "server/rpc/live_publisher.h"
#include "server/web/latency_window.h"
#include "server/web/web_server.h"

namespace legd::app {

// The daemon's per-scan work, on the source's thread: each frame runs
// through the pipeline, goes to the stream subscribers, to following (which
// ages it from its arrival for the motion rule) and, when a browser is
// watching, to the live view. With several LiDARs, their frames take turns
// (one pipeline, one tracker): each is detected in its LiDAR's frame and
// its people handed on in the rig's reference frame. Every part it feeds
// outlives it.
class ScanLoop {
 public:
  struct Parts {
    const Clock* clock = nullptr;
    ScanProcessor* processor = nullptr;
    rpc::LivePublisher* publisher = nullptr;
    FollowingRunner* following = nullptr;  // null: no following
    web::WebServer* web = nullptr;         // null: live view off
    const daemon::ComponentRegistry* components = nullptr;
    const pipeline::SensorRig* rig = nullptr;
    const rpc::FrameTransform* view_frames = nullptr;
    v1::FollowingConfig following_config;  // for the live view; Reconfigure changes it
    bool token_required = false;           // for the live view's controls
  };
  explicit ScanLoop(Parts parts) : p_(parts), following_config_(p_.following_config) {}

  // LiDAR `sensor`'s source's frame callback (any source's thread).
  void OnFrame(const ScanFrame& frame, size_t index, size_t sensor = 0);
  // Daemon.UpdateConfig: `config`'s runtime parts to the pipeline and to
  // following at once, between two frames (no frame sees half of it).
  void Reconfigure(const v1::DaemonConfig& config);

 private:
  // The live view's frame of this scan, when a browser wants one.
  void PublishView(const ScanFrame& frame, const pipeline::PipelineOutput& out,
                   uint64_t scan_sequence, double latency_s, size_t sensor)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const Parts p_;
  legd::Mutex mu_;  // one frame at a time
  web::LatencyWindow view_latency_ ABSL_GUARDED_BY(mu_);
  v1::FollowingConfig following_config_ ABSL_GUARDED_BY(mu_);
  // The other LiDARs' latest scans, for the live view.
  // Each LiDAR's latest scan with its sequence, drawn with the others'.
  struct LatestScan {
    LaserScan scan;
    uint64_t scan_sequence = 0;
  };
  std::vector<std::optional<LatestScan>> latest_ ABSL_GUARDED_BY(mu_);
};

}  // namespace legd::app
