#include "server/rpc/frame_builders.h"

#include <algorithm>
#include <cmath>

#include "google/protobuf/util/time_util.h"
#include "server/rpc/proto_enums.h"

namespace legd::rpc {
namespace {

// The first fields every frame shares (streams.proto); the topic fills in
// sequence and publish_time.
template <typename Msg>
void SetHeader(absl::Time acquisition, uint64_t scan_sequence, const std::string& frame_id,
               Msg* m) {
  *m->mutable_acquisition_time() = ToProtoTime(acquisition);
  m->set_scan_sequence(scan_sequence);
  m->set_frame_id(frame_id);
}

void AddTracks(const std::vector<tracking::TrackedPerson>& people, const TargetFrame& f,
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

void SetLastEvent(const following::LockSnapshot& s, v1::LockEvent* e) {
  e->set_number(s.event_count);
  e->set_kind(ToProto(s.last_event->kind));
  e->set_track_id(s.last_event->track_id);
  e->set_previous_track_id(s.last_event->previous_track_id);
  e->set_reason(s.last_event->reason);
  *e->mutable_time() = ToProtoTime(s.last_event_time);
  if (s.last_event->prediction_distance_m >= 0)
    e->set_prediction_distance_m(s.last_event->prediction_distance_m);
  if (s.last_event->signature_distance >= 0)
    e->set_signature_distance(s.last_event->signature_distance);
}

}  // namespace

google::protobuf::Timestamp ToProtoTime(absl::Time t) {
  if (t == absl::InfinitePast() || t == absl::InfiniteFuture()) return {};
  return google::protobuf::util::TimeUtil::NanosecondsToTimestamp(absl::ToUnixNanos(t));
}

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

void BuildClusterFrame(const LaserScan& scan, uint64_t scan_sequence,
                       const std::vector<perception::LegCandidate>& clusters, const TargetFrame& f,
                       bool legs_only, const std::string& sensor, v1::LegClusterFrame* m) {
  SetHeader(scan.acquisition_time, scan_sequence, f.frame_id, m);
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
  m->set_sensor(sensor);
}

void BuildTrackFrame(const FrameTransform& transform, const PeopleAfterScan& after,
                     const TrackFilter& only, v1::TrackFrame* m) {
  const TargetFrame f = transform.For(only.frame, after.pose);
  SetHeader(after.acquisition_time, after.scan_sequence, f.frame_id, m);
  AddTracks(after.people, f, only, m);
  m->set_sensor(after.sensor);
}

void BuildTargetLock(const following::LockSnapshot& s, const FrameTransform& transform,
                     v1::CoordinateFrame frame, const LockGates& gates, v1::TargetLock* m) {
  const TargetFrame f = transform.For(frame, s.sensor_pose);
  SetHeader(s.scan_acquisition_time, s.scan_sequence, f.frame_id, m);
  const auto& l = s.lock;
  m->set_state(ToProto(l.state));
  m->set_track_id(l.track_id);
  if (l.state == following::LockState::kLocked || l.state == following::LockState::kOccluded ||
      l.state == following::LockState::kSearching) {
    double sx, sy;
    TargetInSensorFrame(l, s.sensor_pose, &sx, &sy);
    double x, y, vx, vy;
    f.from_sensor.Apply(sx, sy, &x, &y);
    Rigid2{0, 0, f.fixed_to_frame_yaw}.Rotate(l.vx, l.vy, &vx, &vy);
    m->set_x_m(x);
    m->set_y_m(y);
    m->set_vx_mps(vx);
    m->set_vy_mps(vy);
    m->set_range_m(std::hypot(sx, sy));
    m->set_bearing_rad(std::atan2(sy, sx));
    m->set_bearing_rate_radps(l.bearing_rate_radps);
    m->set_displacement_m(l.displacement_m);
  }
  m->set_bearing_rate_gate_radps(gates.bearing_rate_radps);
  m->set_displacement_gate_m(gates.displacement_m);
  *m->mutable_since() = ToProtoTime(l.since);
  if (s.last_event) SetLastEvent(s, m->mutable_last_event());
  m->set_following_enabled(s.following_enabled);
  m->set_emergency_stop(s.emergency_stop);
}

void BuildSetpoint(const following::VelocitySetpoint& sp, const std::string& base_frame_id,
                   v1::VelocitySetpoint* m) {
  SetHeader(sp.scan_acquisition_time, sp.scan_sequence, base_frame_id, m);
  *m->mutable_time() = ToProtoTime(sp.time);
  m->set_linear_mps(sp.linear_mps);
  m->set_angular_radps(sp.angular_radps);
  m->set_left_wheel_mps(sp.left_wheel_mps);
  m->set_right_wheel_mps(sp.right_wheel_mps);
  m->set_limit_reason(ToProto(sp.limit_reason));
}

}  // namespace legd::rpc
