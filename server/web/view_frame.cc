#include "server/web/view_frame.h"

#include <cmath>

#include "absl/strings/strip.h"
#include "server/rpc/proto_enums.h"

namespace legd::web {
namespace {

// Millimetres are plenty for drawing and keep the frame small.
double Mm(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

nlohmann::json BuildViewFrame(const ViewInputs& in, const rpc::FrameTransform& frames,
                              const v1::FollowingConfig& following) {
  using nlohmann::json;
  const rpc::TargetFrame base = frames.For(v1::FRAME_BASE, in.sensor_pose);
  const Rigid2 vel{0, 0, base.fixed_to_frame_yaw};
  json j;
  j["scan_sequence"] = in.scan_sequence;
  j["frame_id"] = base.frame_id;
  // The base in the fixed frame, so the page keeps trails over ground.
  {
    const rpc::TargetFrame odom = frames.For(v1::FRAME_ODOM, in.sensor_pose);
    // base -> fixed = (sensor -> fixed) * (base -> sensor) = odom.from_sensor * inverse(mount).
    const Rigid2 p = odom.from_sensor * base.from_sensor.Inverse();
    j["pose"] = {{"x", Mm(p.x)}, {"y", Mm(p.y)}, {"yaw", p.yaw}};
  }

  // Points, coloured by cluster: parallel arrays (x, y, cluster index or -1).
  const auto& scan = *in.scan;
  std::vector<int> cluster_of(scan.ranges_m.size(), -1);
  for (size_t c = 0; c < in.out->clusters.size(); ++c) {
    for (const auto& p : in.out->clusters[c].cluster.points) {
      if (p.beam >= 0 && static_cast<size_t>(p.beam) < cluster_of.size())
        cluster_of[p.beam] = static_cast<int>(c);
    }
  }
  json px = json::array(), py = json::array(), pc = json::array();
  const auto add_points = [&](const LaserScan& points, const Rigid2& on_base,
                              const std::vector<int>* clusters) {
    for (size_t i = 0; i < points.ranges_m.size(); ++i) {
      const float r = points.ranges_m[i];
      if (!points.IsValidRange(r)) continue;
      const double a = points.BeamAngle(i);
      double x, y;
      on_base.Apply(r * std::cos(a), r * std::sin(a), &x, &y);
      px.push_back(Mm(x));
      py.push_back(Mm(y));
      pc.push_back(clusters != nullptr ? (*clusters)[i] : -1);
    }
  };
  const Rigid2 scan_on_base = in.scan_on_base.value_or(base.from_sensor);
  add_points(scan, scan_on_base, &cluster_of);
  for (const auto& [other, on_base] : in.other_scans) add_points(*other, on_base, nullptr);
  j["points"] = {{"x", px}, {"y", py}, {"cluster", pc}};

  json clusters = json::array();
  for (size_t c = 0; c < in.out->clusters.size(); ++c) {
    const auto& cl = in.out->clusters[c];
    double x, y;
    scan_on_base.Apply(cl.cluster.mean_x, cl.cluster.mean_y, &x, &y);
    clusters.push_back({{"id", c},
                        {"x", Mm(x)},
                        {"y", Mm(y)},
                        {"score", Mm(cl.score.score)},
                        {"is_leg", cl.score.is_leg}});
  }
  j["clusters"] = clusters;

  json tracks = json::array();
  for (const auto& p : in.out->people) {
    double x, y, vx, vy;
    base.from_sensor.Apply(p.sensor_x, p.sensor_y, &x, &y);
    vel.Rotate(p.vx, p.vy, &vx, &vy);
    tracks.push_back(
        {{"id", p.id},
         {"x", Mm(x)},
         {"y", Mm(y)},
         {"vx", Mm(vx)},
         {"vy", Mm(vy)},
         {"state", p.state == tracking::PersonState::kOccluded ? "OCCLUDED" : "CONFIRMED"},
         {"confidence", Mm(p.confidence)}});
  }
  j["tracks"] = tracks;

  const auto& l = in.lock.lock;
  json lock = {{"state", rpc::ShortName(l.state)},
               {"track_id", l.track_id},
               {"following_enabled", in.lock.following_enabled},
               {"emergency_stop", in.lock.emergency_stop},
               {"bearing_rate_radps", Mm(l.bearing_rate_radps)},
               {"displacement_m", Mm(l.displacement_m)},
               {"bearing_rate_gate_radps", following.lock().bearing_rate_gate_radps()},
               {"displacement_gate_m", following.lock().displacement_gate_m()}};
  if (l.state == following::LockState::kLocked || l.state == following::LockState::kOccluded ||
      l.state == following::LockState::kSearching) {
    double sx, sy;
    rpc::TargetInSensorFrame(l, in.sensor_pose, &sx, &sy);
    double x, y;
    base.from_sensor.Apply(sx, sy, &x, &y);
    lock["x"] = Mm(x);
    lock["y"] = Mm(y);
    lock["range_m"] = Mm(std::hypot(sx, sy));
    lock["bearing_rad"] = Mm(std::atan2(sy, sx));
  }
  if (in.lock.last_event) {
    lock["last_event"] = {{"number", in.lock.event_count},
                          {"kind", following::LockEventName(in.lock.last_event->kind)},
                          {"track_id", in.lock.last_event->track_id},
                          {"previous_track_id", in.lock.last_event->previous_track_id},
                          {"reason", in.lock.last_event->reason}};
  }
  j["lock"] = lock;

  j["setpoint"] = {{"linear_mps", Mm(in.setpoint.linear_mps)},
                   {"angular_radps", Mm(in.setpoint.angular_radps)},
                   {"left_wheel_mps", Mm(in.setpoint.left_wheel_mps)},
                   {"right_wheel_mps", Mm(in.setpoint.right_wheel_mps)},
                   {"limit_reason", rpc::ShortName(in.setpoint.limit_reason)}};

  json components = json::array();
  for (const auto& c : in.components)
    components.push_back({{"name", c.name}, {"state", c.state}, {"detail", c.detail}});
  json status = {{"scan_rate_hz", Mm(in.scan_rate_hz)},
                 {"latency_p50_ms", Mm(in.latency_p50_ms)},
                 {"latency_p99_ms", Mm(in.latency_p99_ms)},
                 {"dropped_frames", in.dropped_frames},
                 {"components", components},
                 {"mot", nullptr}};
  if (in.mot && in.mot->ground_truth > 0) {
    const auto& m = *in.mot;
    status["mot"] = {{"ground_truth", m.ground_truth},
                     {"matches", m.detections()},
                     {"misses", m.misses},
                     {"false_positives", m.false_positives},
                     {"id_switches", m.switches},
                     {"mota", m.mota()},
                     {"motp_m", m.detections() > 0 ? m.distance_sum / m.detections() : 0.0}};
  }
  j["status"] = status;
  const auto& c = following.controller();
  j["geometry"] = {{"safe_distance_m", c.safe_distance_m()},
                   {"footprint_radius_m", c.footprint_radius_m()},
                   {"stop_margin_m", c.stop_margin_m()}};
  j["token_required"] = in.token_required;
  return j;
}

}  // namespace legd::web
