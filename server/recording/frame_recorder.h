#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "base/rigid2.h"
#include "legd/v1/config.pb.h"
#include "server/daemon/component_registry.h"
#include "server/recording/mcap_recorder.h"
#include "server/rpc/live_publisher.h"

namespace legd::recording {

// The channels of a legd recording, in the order FrameRecorder registers
// them: legd's own frames with their legd.v1 schemas, then the same data
// as Foxglove's well-known schemas.
enum Channel : size_t {
  kScans,         // /legd/scans, legd.v1.Scan (with its odometry pose)
  kLegClusters,   // /legd/leg_clusters, legd.v1.LegClusterFrame (sensor frame)
  kTracks,        // /legd/tracks, legd.v1.TrackFrame (base frame)
  kTargetLock,    // /legd/target_lock, legd.v1.TargetLock (base frame)
  kSetpoints,     // /legd/setpoints, legd.v1.VelocitySetpoint
  kStatus,        // /legd/status, legd.v1.ComponentStatus (each change)
  kFoxgloveScan,  // /scan, foxglove.LaserScan
  kTransforms,    // /tf, foxglove.FrameTransform: laser -> base, base -> odom
  kPeople,        // /people, foxglove.SceneUpdate
  kClusterScene,  // /leg_clusters, foxglove.SceneUpdate
  kTargetScene,   // /target, foxglove.SceneUpdate
  kStopZone,      // /stop_zone, foxglove.SceneUpdate
  kChannelCount,
};

// `path` with "{time}" replaced by `start` in UTC (20261224T231500Z), so a
// daemon restarted with the same --record starts a new recording rather
// than meeting its last one (legd never overwrites).
std::string ExpandRecordingPath(const std::string& path, absl::Time start);

// The channel specs above (the Foxglove ones only when `foxglove`).
std::vector<ChannelSpec> RecordingChannels(bool foxglove);

// Records what the daemon publishes: while recording it subscribes to every
// topic of the publish hub (one subscriber each, counted with the streams)
// and to component state changes, and hands each frame to the McapRecorder,
// which converts and writes it on its own thread. The scan thread only
// queues a reference to the frame it built anyway. Thread-safe.
class FrameRecorder {
 public:
  // `hub`, `components`, `recorder` outlive this. `config`: the robot (its
  // frames and LiDAR mountings) and the stop zone's size.
  // `clock`: when component changes are logged.
  FrameRecorder(const v1::DaemonConfig& config, const Clock* clock, rpc::LivePublisher* hub,
                ComponentRegistry* components, McapRecorder* recorder);
  ~FrameRecorder();

  // Starts recording as `config` says (validated; "{time}" in its path
  // expanded), beginning with every component's state. FAILED_PRECONDITION while recording; the file's
  // errors name it.
  absl::Status Start(const v1::RecordingConfig& config);
  // Stops and finishes the file; the recording's final status.
  absl::Status Stop();
  McapRecorder::Status status() const { return recorder_->status(); }

 private:
  void Unsubscribe();
  void RecordComponent(const ComponentRegistry::Entry& entry);

  const Clock* clock_;
  rpc::LivePublisher* hub_;
  ComponentRegistry* components_;
  McapRecorder* recorder_;
  const std::string base_frame_id_;
  const std::string odom_frame_id_;
  const double stop_radius_m_;
  // Where each LiDAR sits on the base, by its scans' frame id.
  std::map<std::string, Rigid2> sensors_on_base_;
  legd::Mutex mu_;  // the feeds (Start, Stop and a recording's end)
  std::vector<std::shared_ptr<void>> feeds_ ABSL_GUARDED_BY(mu_);
  std::function<void()> unsubscribe_ ABSL_GUARDED_BY(mu_);
};

}  // namespace legd::recording
