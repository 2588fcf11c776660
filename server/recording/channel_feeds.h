#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "base/clock.h"
#include "base/mutex.h"
#include "base/rigid2.h"
#include "legd/v1/config.pb.h"
#include "server/daemon/component_registry.h"
#include "server/recording/message_sink.h"
#include "server/recording/split_mcap_writer.h"
#include "server/rpc/live_publisher.h"

namespace legd::recording {

// The channels legd records and serves to Foxglove, in this order: legd's
// own frames with their legd.v1 schemas, then the same data as Foxglove's
// well-known schemas.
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

// The channel specs above (the Foxglove ones only when `foxglove`).
std::vector<ChannelSpec> RecordingChannels(bool foxglove);

// Feeds what the daemon publishes into legd's channels: while subscribed
// it takes every topic of the publish hub (one subscriber each, counted
// with the streams) and every component state change (every component's
// state first), and hands each as a job to `enqueue`, which runs it off
// the scan thread to write the frame's messages. The scan thread only
// queues a reference to the frame it built anyway. Thread-safe.
class ChannelFeeds {
 public:
  // `bytes`: about what the job will write (for a bounded queue).
  using Enqueue = std::function<void(size_t bytes, MessageJob job)>;

  // `hub`, `components` outlive this. `config`: the robot (its frames and
  // LiDAR mountings) and the stop zone's size. `clock`: when component
  // changes are logged.
  ChannelFeeds(const v1::DaemonConfig& config, const Clock* clock, rpc::LivePublisher* hub,
               daemon::ComponentRegistry* components);
  ~ChannelFeeds();  // unsubscribes

  // Starts feeding (the Foxglove channels too when `foxglove`); replaces a
  // feed still subscribed. UNAVAILABLE once the hub takes no subscribers
  // (the daemon is stopping).
  absl::Status Subscribe(bool foxglove, Enqueue enqueue);
  // Stops feeding; after it returns `enqueue` is not called again.
  void Unsubscribe();

  struct Gate;

  // Daemon.UpdateConfig: the stop zone's radius (footprint + stop margin)
  // from `following` for the frames after this.
  void SetFollowing(const v1::FollowingConfig& following);

 private:
  void UnsubscribeLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void PostComponent(const daemon::ComponentRegistry::Entry& entry, const Enqueue& enqueue) const;

  const Clock* clock_;
  rpc::LivePublisher* hub_;
  daemon::ComponentRegistry* components_;
  const std::string base_frame_id_;
  const std::string odom_frame_id_;
  // The stop zone drawn on /stop_zone: shared with the feeds' writers, so
  // an UpdateConfig reaches the ones already subscribed.
  const std::shared_ptr<std::atomic<double>> stop_radius_m_;
  // Where each LiDAR sits on the base, by its scans' frame id.
  std::map<std::string, Rigid2> sensors_on_base_;
  legd::Mutex mu_;  // Subscribe and Unsubscribe, each whole
  std::vector<std::shared_ptr<void>> feeds_ ABSL_GUARDED_BY(mu_);
  std::shared_ptr<Gate> gate_ ABSL_GUARDED_BY(mu_);
  std::function<void()> unsubscribe_ ABSL_GUARDED_BY(mu_);
  int listener_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace legd::recording
