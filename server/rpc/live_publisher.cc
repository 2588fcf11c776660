#include "server/rpc/live_publisher.h"

#include <cmath>

#include "server/rpc/frame_builders.h"

namespace legd::rpc {
namespace {

const std::string kNoSensorName;

}  // namespace

LivePublisher::LivePublisher(const v1::RobotConfig& robot, const v1::TargetLockConfig& lock,
                             const Clock* clock, metrics::Registry* m)
    : transform_(robot),
      bearing_rate_gate_radps_(lock.bearing_rate_gate_radps()),
      displacement_gate_m_(lock.displacement_gate_m()),
      clock_(clock),
      scans_("StreamScans", m),
      clusters_("StreamLegClusters", m),
      tracks_("StreamTracks", m),
      target_lock_("StreamTargetLock", m),
      setpoints_("StreamVelocitySetpoints", m),
      flusher_([this] { FlushHeld(); }, absl::Milliseconds(1)) {
  auto* lat =
      m->NewHistogramFamily("legd_stage_latency_seconds", "Wall-clock time of each per-scan stage",
                            metrics::kStageLatencyBuckets);
  publish_latency_ = lat->Add({{"stage", "publish"}});
  end_to_end_latency_ =
      m->NewHistogramFamily("legd_end_to_end_latency_seconds",
                            "From the scan's last beam to its frames handed to subscribers",
                            metrics::kEndToEndLatencyBuckets)
          ->Add({});
}

void LivePublisher::FlushHeld() {
  scans_.FlushHeld();
  clusters_.FlushHeld();
  tracks_.FlushHeld();
  target_lock_.FlushHeld();
  setpoints_.FlushHeld();
}

int LivePublisher::ClusterVariant(v1::CoordinateFrame frame, bool legs_only) {
  return FrameTransform::Index(frame) + (legs_only ? 3 : 0);
}

void LivePublisher::SetLockGates(const v1::TargetLockConfig& lock) {
  bearing_rate_gate_radps_.store(lock.bearing_rate_gate_radps());
  displacement_gate_m_.store(lock.displacement_gate_m());
}

int LivePublisher::TrackVariant(v1::CoordinateFrame frame, bool confirmed_only) {
  return FrameTransform::Index(frame) + (confirmed_only ? 3 : 0);
}

absl::StatusOr<TrackFilterSet::Lease> LivePublisher::TrackLease(const TrackFilter& filter) {
  if (!filter.by_place())
    return TrackFilterSet::Lease{TrackVariant(filter.frame, filter.confirmed_only), nullptr};
  return track_filters_.Acquire(filter);
}

std::optional<TrackFilter> LivePublisher::TrackFilterOf(int variant) const {
  if (variant >= TrackFilterSet::kFirstVariant) return track_filters_.Find(variant);
  TrackFilter f;
  f.frame = FrameTransform::FromIndex(variant % 3);
  f.confirmed_only = variant >= 3;
  return f;
}

absl::StatusOr<v1::TrackFrame> LivePublisher::TracksFrame(
    const v1::GetTracksRequest& request) const {
  std::optional<PeopleAfterScan> latest;
  {
    legd::MutexLock l(&latest_mu_);
    latest = latest_tracks_;
  }
  // Not UNAVAILABLE: the daemon answered (clients retry that, and legctl
  // would call it unreachable).
  if (!latest) return absl::FailedPreconditionError("no scan has been processed yet");
  v1::TrackFrame m;
  BuildTrackFrame(transform_, *latest, TrackFilter::Of(request), &m);
  *m.mutable_publish_time() = ToProtoTime(clock_->Now());
  return m;
}

void LivePublisher::OnScan(const LaserScan& scan, uint64_t scan_sequence, uint64_t scan_number,
                           const std::optional<Rigid2>& pose, const pipeline::PipelineOutput& out,
                           absl::Time completed, const ScanOrigin* origin) {
  const absl::Time start = clock_->Now();
  // The scan and its clusters are in its LiDAR's frame.
  const std::string& sensor = origin != nullptr ? origin->sensor : kNoSensorName;
  const std::string& scan_frame =
      origin != nullptr ? origin->frame_id : transform_.sensor_frame_id();
  const auto clusters_in = [&](v1::CoordinateFrame frame) {
    return origin != nullptr
               ? transform_.For(frame, origin->pose, origin->on_base, origin->frame_id)
               : transform_.For(frame, pose);
  };
  scans_.Publish(
      [&](int, v1::Scan* m) {
        BuildScan(scan, scan_sequence, scan_number, scan_frame, m);
        m->set_sensor(sensor);
        const std::optional<Rigid2>& odometry = origin != nullptr ? origin->pose : pose;
        if (odometry) {
          m->mutable_odometry_pose()->set_x_m(odometry->x);
          m->mutable_odometry_pose()->set_y_m(odometry->y);
          m->mutable_odometry_pose()->set_yaw_rad(odometry->yaw);
        }
      },
      start);
  clusters_.Publish(
      [&](int variant, v1::LegClusterFrame* m) {
        BuildClusterFrame(scan, scan_sequence, out.clusters,
                          clusters_in(FrameTransform::FromIndex(variant % 3)), variant >= 3, sensor,
                          m);
      },
      start);
  PeopleAfterScan after{out.people, pose, scan.acquisition_time, scan_sequence, sensor};
  tracks_.Publish(
      [&](int variant, v1::TrackFrame* m) {
        // Always found: a published variant has a subscriber holding it.
        if (const std::optional<TrackFilter> only = TrackFilterOf(variant))
          BuildTrackFrame(transform_, after, *only, m);
      },
      start);
  {
    legd::MutexLock l(&latest_mu_);
    latest_tracks_ = std::move(after);
  }
  const absl::Time end = clock_->Now();
  publish_latency_->Observe(absl::ToDoubleSeconds(end - start));
  end_to_end_latency_->Observe(std::max(0.0, absl::ToDoubleSeconds(end - completed)));
}

v1::TargetLock LivePublisher::TargetLockFrame(const following::LockSnapshot& s,
                                              v1::CoordinateFrame frame) const {
  v1::TargetLock m;
  BuildTargetLock(s, transform_, frame, lock_gates(), &m);
  *m.mutable_publish_time() = ToProtoTime(clock_->Now());
  return m;
}

LockGates LivePublisher::lock_gates() const {
  return {bearing_rate_gate_radps_.load(), displacement_gate_m_.load()};
}

void LivePublisher::OnTargetLock(const following::LockSnapshot& lock) {
  target_lock_.Publish(
      [&](int variant, v1::TargetLock* m) {
        BuildTargetLock(lock, transform_, FrameTransform::FromIndex(variant), lock_gates(), m);
      },
      clock_->Now());
}

void LivePublisher::OnSetpoint(const following::VelocitySetpoint& sp) {
  setpoints_.Publish(
      [&](int, v1::VelocitySetpoint* m) { BuildSetpoint(sp, transform_.base_frame_id(), m); },
      clock_->Now());
}

void LivePublisher::CloseAll(const absl::Status& why) {
  scans_.CloseAll(why);
  clusters_.CloseAll(why);
  tracks_.CloseAll(why);
  target_lock_.CloseAll(why);
  setpoints_.CloseAll(why);
}

std::vector<TopicStats> LivePublisher::Stats() const {
  return {scans_.stats(), clusters_.stats(), tracks_.stats(), target_lock_.stats(),
          setpoints_.stats()};
}

}  // namespace legd::rpc
