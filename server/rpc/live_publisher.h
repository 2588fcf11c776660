#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/clock.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "legd/v1/config.pb.h"
#include "legd/v1/following.pb.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"
#include "server/following/following_listener.h"
#include "server/pipeline/perception_pipeline.h"
#include "server/rpc/frame_builders.h"
#include "server/rpc/frame_transform.h"
#include "server/rpc/held_frame_flusher.h"
#include "server/rpc/topic.h"
#include "server/rpc/track_filter.h"
#include "server/rpc/track_filter_set.h"

namespace legd::rpc {

// The publish hub of the API: one topic per streaming RPC, fed by the scan
// thread (scans, clusters, tracks) and by following (lock, setpoints).
// Frames are built here, once per coordinate frame some subscriber asked
// for, and handed to the topics; nothing here waits on a client. A frame a
// client's max_rate_hz held back is sent at its slot by a timer thread, so
// the last setpoint - the zero that stopped the robot - always arrives,
// within one of the client's periods and a millisecond.
class LivePublisher final : public following::FollowingListener {
 public:
  // The LiDAR a scan came from, on a robot with several: its name, frame,
  // mounting pose and pose in the fixed frame (its scans and clusters are
  // in its frame; tracks in the robot's, at `robot`'s sensor pose).
  struct ScanOrigin {
    std::string sensor;
    std::string frame_id;
    Rigid2 on_base;
    std::optional<Rigid2> pose;
  };
  LivePublisher(const v1::RobotConfig& robot, const v1::TargetLockConfig& lock, const Clock* clock,
                metrics::Registry* metrics);

  // After the pipeline ran on `scan`, the `scan_sequence`-th scan the daemon
  // processed (`scan_number`: the source's own counter; `pose`: the sensor
  // in the fixed frame; `completed`: when the scan was complete, on this
  // host's clock, for the end-to-end latency). `origin` null: the LiDAR
  // is the one `robot` places.
  void OnScan(const LaserScan& scan, uint64_t scan_sequence, uint64_t scan_number,
              const std::optional<Rigid2>& pose, const pipeline::PipelineOutput& out,
              absl::Time completed, const ScanOrigin* origin = nullptr);
  void OnTargetLock(const following::LockSnapshot& lock) override;
  void OnSetpoint(const following::VelocitySetpoint& sent) override;

  // Finishes every stream with `why` (UNAVAILABLE at shutdown).
  void CloseAll(const absl::Status& why);

  // For unary responses: the lock as a frame (no sequence, publish time now).
  v1::TargetLock TargetLockFrame(const following::LockSnapshot& lock,
                                 v1::CoordinateFrame frame) const;
  // Daemon.UpdateConfig: the gates TargetLock frames show from now on.
  void SetLockGates(const v1::TargetLockConfig& lock);

  Topic<v1::Scan>& scans() { return scans_; }
  Topic<v1::LegClusterFrame>& clusters() { return clusters_; }
  Topic<v1::TrackFrame>& tracks() { return tracks_; }
  Topic<v1::TargetLock>& target_lock() { return target_lock_; }
  Topic<v1::VelocitySetpoint>& setpoints() { return setpoints_; }

  std::vector<TopicStats> Stats() const;
  // Sends what rate-limited streams hold once its slot has come (the
  // flusher thread does, every millisecond; tests on a fake clock too).
  void FlushHeld();

  // Variants of the clusters topic: frame index + 3 * legs_only.
  static int ClusterVariant(v1::CoordinateFrame frame, bool legs_only);
  // Variants of the tracks topic without a filter by place: frame index + 3
  // * confirmed_only (a frame is built only for the variants that have
  // subscribers).
  static int TrackVariant(v1::CoordinateFrame frame, bool confirmed_only);
  // The variant of any tracks filter, held by the lease: TrackVariant, or
  // one of the numbered filters by place (RESOURCE_EXHAUSTED when
  // TrackFilterSet::kDefaultCapacity are in use).
  absl::StatusOr<TrackFilterSet::Lease> TrackLease(const TrackFilter& filter);
  // Distinct filters by place streams hold now.
  size_t track_filters_in_use() const { return track_filters_.size(); }

  // For Perception.GetTracks: the people after the latest scan as a frame
  // (no sequence, publish time now), filtered as asked; FAILED_PRECONDITION
  // before the first scan.
  absl::StatusOr<v1::TrackFrame> TracksFrame(const v1::GetTracksRequest& request) const;

 private:
  // The gates TargetLock frames show now.
  LockGates lock_gates() const;
  // The filter a tracks variant stands for; none for a freed one.
  std::optional<TrackFilter> TrackFilterOf(int variant) const;

  const FrameTransform transform_;
  // The lock's gates shown with each TargetLock (SetLockGates changes them).
  std::atomic<double> bearing_rate_gate_radps_;
  std::atomic<double> displacement_gate_m_;
  const Clock* clock_;
  Topic<v1::Scan> scans_;
  Topic<v1::LegClusterFrame> clusters_;
  Topic<v1::TrackFrame> tracks_;
  Topic<v1::TargetLock> target_lock_;
  Topic<v1::VelocitySetpoint> setpoints_;
  TrackFilterSet track_filters_;
  metrics::Histogram* publish_latency_;
  metrics::Histogram* end_to_end_latency_;
  // The latest scan's people, for GetTracks (a few dozen values a scan).
  mutable legd::Mutex latest_mu_;
  std::optional<PeopleAfterScan> latest_tracks_ ABSL_GUARDED_BY(latest_mu_);
  // Last: it flushes the topics above.
  HeldFrameFlusher flusher_;
};

}  // namespace legd::rpc
