#include "server/web/view_frame.h"

#include <cstring>

#include "proto/proto_json.h"
#include "server/rpc/frame_builders.h"

namespace legd::web {
namespace {

void SetPose(const Rigid2& p, v1::SensorPose* m) {
  m->set_x_m(p.x);
  m->set_y_m(p.y);
  m->set_yaw_rad(p.yaw);
}

// Little-endian bytes of `values`, 4 a value (the page reads them with a
// DataView).
template <typename T>
std::string PackLittleEndian(const T* values, size_t n) {
  static_assert(sizeof(T) == 4);
  std::string bytes(4 * n, '\0');
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &values[i], 4);
    for (int k = 0; k < 4; ++k) bytes[4 * i + k] = static_cast<char>((u >> (8 * k)) & 0xff);
  }
  return bytes;
}

// A scan as StreamScans sends it, placed on the base; its ranges packed,
// its intensities left out (the page draws points).
v1::ViewScan* AddScan(const LaserScan& scan, uint64_t scan_sequence, const std::string& sensor,
                      const std::string& frame_id, const Rigid2& on_base, v1::ViewFrame* f) {
  v1::ViewScan* s = f->add_scans();
  v1::Scan* m = s->mutable_scan();
  rpc::BuildScan(scan, scan_sequence, scan.sequence, frame_id, m);
  m->set_sensor(sensor);
  m->clear_intensities();
  s->set_ranges(PackLittleEndian(m->ranges_m().data(), m->ranges_m_size()));
  m->clear_ranges_m();
  SetPose(on_base, s->mutable_on_base());
  return s;
}

// Per beam, the index of the cluster its point belongs to, or -1.
void SetBeamClusters(const LaserScan& scan, const std::vector<perception::LegCandidate>& clusters,
                     v1::ViewScan* s) {
  std::vector<int32_t> of(scan.ranges_m.size(), -1);
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (const auto& p : clusters[c].cluster.points) {
      if (p.beam >= 0 && static_cast<size_t>(p.beam) < of.size())
        of[p.beam] = static_cast<int32_t>(c);
    }
  }
  s->set_beam_cluster(PackLittleEndian(of.data(), of.size()));
}

void SetStatus(const ViewInputs& in, v1::ViewStatus* s) {
  s->set_scan_rate_hz(in.scan_rate_hz);
  s->set_latency_p50_ms(in.latency_p50_ms);
  s->set_latency_p99_ms(in.latency_p99_ms);
  s->set_dropped_frames(in.dropped_frames);
  for (const auto& c : in.components) *s->add_components() = c;
  if (!in.mot || in.mot->ground_truth == 0) return;
  const evaluation::MotSummary& m = *in.mot;
  v1::ViewMot* mot = s->mutable_mot();
  mot->set_ground_truth(m.ground_truth);
  mot->set_matches(m.detections());
  mot->set_misses(m.misses);
  mot->set_false_positives(m.false_positives);
  mot->set_id_switches(m.switches);
  mot->set_mota(m.mota());
  mot->set_motp_m(m.detections() > 0 ? m.distance_sum / m.detections() : 0.0);
}

}  // namespace

v1::ViewFrame BuildViewFrame(const ViewInputs& in, const rpc::FrameTransform& frames,
                             const v1::FollowingConfig& following) {
  v1::ViewFrame f;
  const rpc::TargetFrame base = frames.For(v1::FRAME_BASE, in.sensor_pose);
  f.set_scan_sequence(in.scan_sequence);
  f.set_frame_id(base.frame_id);
  // base -> fixed = (sensor -> fixed) * (base -> sensor) = odom.from_sensor * inverse(mount).
  const rpc::TargetFrame odom = frames.For(v1::FRAME_ODOM, in.sensor_pose);
  SetPose(odom.from_sensor * base.from_sensor.Inverse(), f.mutable_pose());

  const Rigid2 scan_on_base = in.scan_on_base.value_or(base.from_sensor);
  const std::string& scan_frame =
      in.scan_frame_id.empty() ? frames.sensor_frame_id() : in.scan_frame_id;
  SetBeamClusters(*in.scan, in.out->clusters,
                  AddScan(*in.scan, in.scan_sequence, in.sensor, scan_frame, scan_on_base, &f));
  for (const auto& other : in.other_scans)
    AddScan(*other.scan, other.scan_sequence, other.sensor, other.frame_id, other.on_base, &f);

  const rpc::TargetFrame clusters_on_base{scan_on_base, base.fixed_to_frame_yaw, base.frame_id};
  rpc::BuildClusterFrame(*in.scan, in.scan_sequence, in.out->clusters, clusters_on_base,
                         /*legs_only=*/false, in.sensor, f.mutable_clusters());
  rpc::TrackFilter all;
  all.frame = v1::FRAME_BASE;
  const rpc::PeopleAfterScan after{in.out->people, in.sensor_pose, in.scan->acquisition_time,
                                   in.scan_sequence, in.sensor};
  rpc::BuildTrackFrame(frames, after, all, f.mutable_tracks());
  const rpc::LockGates gates{following.lock().bearing_rate_gate_radps(),
                             following.lock().displacement_gate_m()};
  rpc::BuildTargetLock(in.lock, frames, v1::FRAME_BASE, gates, f.mutable_lock());
  rpc::BuildSetpoint(in.setpoint, frames.base_frame_id(), f.mutable_setpoint());

  SetStatus(in, f.mutable_status());
  const auto& c = following.controller();
  f.mutable_geometry()->set_safe_distance_m(c.safe_distance_m());
  f.mutable_geometry()->set_footprint_radius_m(c.footprint_radius_m());
  f.mutable_geometry()->set_stop_margin_m(c.stop_margin_m());
  f.set_token_required(in.token_required);
  return f;
}

std::string ViewFrameJson(const v1::ViewFrame& frame) { return ProtoJson(frame); }

}  // namespace legd::web
