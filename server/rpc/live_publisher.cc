#include "server/rpc/live_publisher.h"

#include <cmath>

#include "google/protobuf/util/time_util.h"
#include "server/rpc/proto_enums.h"

namespace legd::rpc {
namespace {

using google::protobuf::util::TimeUtil;

google::protobuf::Timestamp ToProto(absl::Time t) {
  if (t == absl::InfinitePast() || t == absl::InfiniteFuture()) return {};
  return TimeUtil::NanosecondsToTimestamp(absl::ToUnixNanos(t));
}

// The first fields every frame shares (streams.proto); the topic fills in
// sequence and publish_time.
template <typename Msg>
void SetHeader(absl::Time acquisition, uint64_t scan_sequence, const std::string& frame_id,
               Msg* m) {
  *m->mutable_acquisition_time() = ToProto(acquisition);
  m->set_scan_sequence(scan_sequence);
  m->set_frame_id(frame_id);
}

const std::string kNoSensorName;

void BuildScan(const LaserScan& scan, uint64_t scan_sequence, uint64_t scan_number,
               const std::string& frame_id, v1::Scan* m) {
  SetHeader(scan.acquisition_time, scan_sequence, frame_id, m);
  m->set_scan_number(scan_number);
  m->set_angle_min_rad(scan.angle_min_rad);
  m->set_angle_increment_rad(scan.angle_increment_rad);
  m->set_range_min_m(scan.range_min_m);
  m->set_range_max_m(scan.range_max_m);
  m->mutable_ranges_m()->Reserve(static_cast<int>(scan.ranges_m.size()));
  // +inf (no echo: free space) and NaN (missing: unknown) stay apart, as the
  // stop zone needs them; -inf is no valid reading and becomes NaN.
  for (float r : scan.ranges_m) m->add_ranges_m(std::isfinite(r) || r > 0 ? r : std::nanf(""));
  m->mutable_intensities()->Add(scan.intensities.begin(), scan.intensities.end());
  m->set_scan_duration_s(scan.beam_time_offset_s.empty() ? 0.0 : scan.beam_time_offset_s.back());
}

void BuildClusters(const std::vector<perception::LegCandidate>& clusters, const TargetFrame& f,
                   bool legs_only, v1::LegClusterFrame* m) {
  for (size_t i = 0; i < clusters.size(); ++i) {
    const auto& c = clusters[i];
    if (legs_only && !c.score.is_leg) continue;
    auto* p = m->add_clusters();
    p->set_id(static_cast<uint32_t>(i));
    double x, y;
    f.from_sensor.Apply(c.cluster.mean_x, c.cluster.mean_y, &x, &y);
    p->set_x_m(x);
    p->set_y_m(y);
    p->set_girth_m(c.features.girth_m);
    p->set_width_m(c.features.width_m);
    p->set_density_weight(c.score.density_weight);
    p->set_score(c.score.score);
    p->set_is_leg(c.score.is_leg);
    p->set_first_index(static_cast<uint32_t>(std::max(c.cluster.first_beam(), 0)));
    p->set_num_points(static_cast<uint32_t>(c.cluster.points.size()));
  }
}

void BuildTracks(const std::vector<tracking::TrackedPerson>& people, const TargetFrame& f,
                 const TrackFilter& only, v1::TrackFrame* m) {
  const Rigid2 vel_rot{0, 0, f.fixed_to_frame_yaw};
  for (const auto& person : people) {
    const bool occluded = person.state == tracking::PersonState::kOccluded;
    const double range = std::hypot(person.sensor_x, person.sensor_y);
    double x, y;
    f.from_sensor.Apply(person.sensor_x, person.sensor_y, &x, &y);
    if (!only.Keeps(occluded, range, x, y)) continue;
    auto* t = m->add_tracks();
    t->set_id(person.id);
    double vx, vy;
    vel_rot.Rotate(person.vx, person.vy, &vx, &vy);
    t->set_x_m(x);
    t->set_y_m(y);
    t->set_vx_mps(vx);
    t->set_vy_mps(vy);
    t->set_confidence(person.confidence);
    t->set_state(occluded ? v1::TRACK_STATE_OCCLUDED : v1::TRACK_STATE_CONFIRMED);
    t->set_legs(static_cast<uint32_t>(std::max(person.legs, 0)));
    t->set_range_m(range);
    t->set_bearing_rad(std::atan2(person.sensor_y, person.sensor_x));
  }
}

// The frame StreamTracks and GetTracks send for `after`, filtered by `only`
// in its frame.
void BuildTrackFrame(const FrameTransform& transform, const PeopleAfterScan& after,
                     const TrackFilter& only, v1::TrackFrame* m) {
  const TargetFrame f = transform.For(only.frame, after.pose);
  SetHeader(after.acquisition_time, after.scan_sequence, f.frame_id, m);
  BuildTracks(after.people, f, only, m);
  m->set_sensor(after.sensor);
}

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
  *m.mutable_publish_time() = ToProto(clock_->Now());
  return m;
}

void LivePublisher::OnScan(const LaserScan& scan, uint64_t scan_sequence, uint64_t scan_number,
                           const std::optional<Rigid2>& pose, const PipelineOutput& out,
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
        const TargetFrame f = clusters_in(FrameTransform::FromIndex(variant % 3));
        SetHeader(scan.acquisition_time, scan_sequence, f.frame_id, m);
        BuildClusters(out.clusters, f, variant >= 3, m);
        m->set_sensor(sensor);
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
  const TargetFrame f = transform_.For(frame, s.sensor_pose);
  SetHeader(s.scan_acquisition_time, s.scan_sequence, f.frame_id, &m);
  *m.mutable_publish_time() = ToProto(clock_->Now());
  const auto& l = s.lock;
  m.set_state(ToProto(l.state));
  m.set_track_id(l.track_id);
  if (l.state == following::LockState::kLocked || l.state == following::LockState::kOccluded ||
      l.state == following::LockState::kSearching) {
    double sx, sy;
    TargetInSensorFrame(l, s.sensor_pose, &sx, &sy);
    double x, y, vx, vy;
    f.from_sensor.Apply(sx, sy, &x, &y);
    Rigid2{0, 0, f.fixed_to_frame_yaw}.Rotate(l.vx, l.vy, &vx, &vy);
    m.set_x_m(x);
    m.set_y_m(y);
    m.set_vx_mps(vx);
    m.set_vy_mps(vy);
    m.set_range_m(std::hypot(sx, sy));
    m.set_bearing_rad(std::atan2(sy, sx));
    m.set_bearing_rate_radps(l.bearing_rate_radps);
    m.set_displacement_m(l.displacement_m);
  }
  m.set_bearing_rate_gate_radps(bearing_rate_gate_radps_.load());
  m.set_displacement_gate_m(displacement_gate_m_.load());
  *m.mutable_since() = ToProto(l.since);
  if (s.last_event) {
    auto* e = m.mutable_last_event();
    e->set_number(s.event_count);
    e->set_kind(ToProto(s.last_event->kind));
    e->set_track_id(s.last_event->track_id);
    e->set_previous_track_id(s.last_event->previous_track_id);
    e->set_reason(s.last_event->reason);
    *e->mutable_time() = ToProto(s.last_event_time);
    if (s.last_event->prediction_distance_m >= 0)
      e->set_prediction_distance_m(s.last_event->prediction_distance_m);
    if (s.last_event->signature_distance >= 0)
      e->set_signature_distance(s.last_event->signature_distance);
  }
  m.set_following_enabled(s.following_enabled);
  m.set_emergency_stop(s.emergency_stop);
  return m;
}

void LivePublisher::OnTargetLock(const following::LockSnapshot& lock) {
  target_lock_.Publish(
      [&](int variant, v1::TargetLock* m) {
        *m = TargetLockFrame(lock, FrameTransform::FromIndex(variant));
      },
      clock_->Now());
}

void LivePublisher::OnSetpoint(const following::VelocitySetpoint& sp) {
  setpoints_.Publish(
      [&](int, v1::VelocitySetpoint* m) {
        SetHeader(sp.scan_acquisition_time, sp.scan_sequence, transform_.base_frame_id(), m);
        *m->mutable_time() = ToProto(sp.time);
        m->set_linear_mps(sp.linear_mps);
        m->set_angular_radps(sp.angular_radps);
        m->set_left_wheel_mps(sp.left_wheel_mps);
        m->set_right_wheel_mps(sp.right_wheel_mps);
        m->set_limit_reason(ToProto(sp.limit_reason));
      },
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
