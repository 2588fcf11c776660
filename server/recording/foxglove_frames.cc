#include "server/recording/foxglove_frames.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace legd::recording {
namespace {

struct Rgba {
  double r, g, b, a;
};
constexpr Rgba kPersonBlue{0.2, 0.5, 1.0, 0.6};
constexpr Rgba kOccludedGrey{0.6, 0.6, 0.6, 0.4};
constexpr Rgba kLegOrange{1.0, 0.55, 0.0, 0.9};
constexpr Rgba kClutterGrey{0.5, 0.5, 0.5, 0.6};
constexpr Rgba kLockedGreen{0.1, 0.85, 0.2, 0.9};
constexpr Rgba kUnsureAmber{1.0, 0.75, 0.0, 0.9};
constexpr Rgba kStopRed{0.9, 0.1, 0.1, 0.25};
constexpr Rgba kFreeGreen{0.1, 0.8, 0.2, 0.12};
constexpr Rgba kTextWhite{1, 1, 1, 1};

// People drawn 1.7 m tall; discs on the floor 2 cm thick.
constexpr double kPersonHeightM = 1.7, kPersonDiameterM = 0.5, kDiscM = 0.02;

void SetColor(const Rgba& c, foxglove::Color* out) {
  out->set_r(c.r);
  out->set_g(c.g);
  out->set_b(c.b);
  out->set_a(c.a);
}

void SetPlanarPose(double x, double y, double z, double yaw, foxglove::Pose* pose) {
  pose->mutable_position()->set_x(x);
  pose->mutable_position()->set_y(y);
  pose->mutable_position()->set_z(z);
  pose->mutable_orientation()->set_z(std::sin(yaw / 2));
  pose->mutable_orientation()->set_w(std::cos(yaw / 2));
}

void SetPlanarTransform(const Rigid2& t, foxglove::FrameTransform* out) {
  out->mutable_translation()->set_x(t.x);
  out->mutable_translation()->set_y(t.y);
  out->mutable_rotation()->set_z(std::sin(t.yaw / 2));
  out->mutable_rotation()->set_w(std::cos(t.yaw / 2));
}

// An update that replaces everything the previous one drew.
foxglove::SceneUpdate Replacing(const google::protobuf::Timestamp& stamp) {
  foxglove::SceneUpdate u;
  auto* d = u.add_deletions();
  *d->mutable_timestamp() = stamp;
  d->set_type(foxglove::SceneEntityDeletion::ALL);
  return u;
}

foxglove::SceneEntity* AddEntity(const google::protobuf::Timestamp& stamp,
                                 const std::string& frame_id, std::string id,
                                 foxglove::SceneUpdate* u) {
  auto* e = u->add_entities();
  *e->mutable_timestamp() = stamp;
  e->set_frame_id(frame_id);
  e->set_id(std::move(id));
  return e;
}

void AddDisc(double x, double y, double diameter, const Rgba& color, foxglove::SceneEntity* e) {
  auto* c = e->add_cylinders();
  SetPlanarPose(x, y, kDiscM / 2, 0, c->mutable_pose());
  c->mutable_size()->set_x(diameter);
  c->mutable_size()->set_y(diameter);
  c->mutable_size()->set_z(kDiscM);
  c->set_bottom_scale(1);
  c->set_top_scale(1);
  SetColor(color, c->mutable_color());
}

void AddLabel(double x, double y, double z, std::string text, foxglove::SceneEntity* e) {
  auto* t = e->add_texts();
  SetPlanarPose(x, y, z, 0, t->mutable_pose());
  t->set_billboard(true);
  t->set_font_size(14);
  t->set_scale_invariant(true);
  SetColor(kTextWhite, t->mutable_color());
  t->set_text(std::move(text));
}

// The stamp a frame is drawn at: when its scan was taken.
template <typename Frame>
const google::protobuf::Timestamp& Stamp(const Frame& f) {
  return f.acquisition_time();
}

}  // namespace

foxglove::LaserScan FoxgloveLaserScan(const v1::Scan& scan) {
  foxglove::LaserScan out;
  *out.mutable_timestamp() = Stamp(scan);
  out.set_frame_id(scan.frame_id());
  out.mutable_pose()->mutable_orientation()->set_w(1);
  const int n = scan.ranges_m_size();
  out.set_start_angle(scan.angle_min_rad());
  out.set_end_angle(scan.angle_min_rad() + scan.angle_increment_rad() * std::max(0, n - 1));
  out.mutable_ranges()->Reserve(n);
  for (float r : scan.ranges_m()) out.add_ranges(r);
  out.mutable_intensities()->Reserve(scan.intensities_size());
  for (float i : scan.intensities()) out.add_intensities(i);
  return out;
}

foxglove::FrameTransform SensorOnBase(const v1::Scan& scan, const std::string& base_frame_id,
                                      const Rigid2& sensor_on_base) {
  foxglove::FrameTransform out;
  *out.mutable_timestamp() = Stamp(scan);
  out.set_parent_frame_id(base_frame_id);
  out.set_child_frame_id(scan.frame_id());
  SetPlanarTransform(sensor_on_base, &out);
  return out;
}

foxglove::FrameTransform BaseInOdom(const v1::Scan& scan, const std::string& odom_frame_id,
                                    const std::string& base_frame_id,
                                    const Rigid2& sensor_on_base) {
  const v1::SensorPose& p = scan.odometry_pose();
  const Rigid2 base = Rigid2{p.x_m(), p.y_m(), p.yaw_rad()} * sensor_on_base.Inverse();
  foxglove::FrameTransform out;
  *out.mutable_timestamp() = Stamp(scan);
  out.set_parent_frame_id(odom_frame_id);
  out.set_child_frame_id(base_frame_id);
  SetPlanarTransform(base, &out);
  return out;
}

foxglove::SceneUpdate FoxglovePeople(const v1::TrackFrame& tracks) {
  foxglove::SceneUpdate u = Replacing(Stamp(tracks));
  for (const v1::Track& t : tracks.tracks()) {
    auto* e = AddEntity(Stamp(tracks), tracks.frame_id(), absl::StrCat("person/", t.id()), &u);
    auto* c = e->add_cylinders();
    SetPlanarPose(t.x_m(), t.y_m(), kPersonHeightM / 2, 0, c->mutable_pose());
    c->mutable_size()->set_x(kPersonDiameterM);
    c->mutable_size()->set_y(kPersonDiameterM);
    c->mutable_size()->set_z(kPersonHeightM);
    c->set_bottom_scale(1);
    c->set_top_scale(1);
    SetColor(t.state() == v1::TRACK_STATE_CONFIRMED ? kPersonBlue : kOccludedGrey,
             c->mutable_color());
    const double speed = std::hypot(t.vx_mps(), t.vy_mps());
    if (speed > 0.05) {
      auto* a = e->add_arrows();
      SetPlanarPose(t.x_m(), t.y_m(), 1.0, std::atan2(t.vy_mps(), t.vx_mps()), a->mutable_pose());
      a->set_shaft_length(speed);
      a->set_shaft_diameter(0.04);
      a->set_head_length(0.12);
      a->set_head_diameter(0.1);
      SetColor(kPersonBlue, a->mutable_color());
    }
    AddLabel(t.x_m(), t.y_m(), kPersonHeightM + 0.15, absl::StrCat(t.id()), e);
  }
  return u;
}

foxglove::SceneUpdate FoxgloveClusters(const v1::LegClusterFrame& clusters) {
  foxglove::SceneUpdate u = Replacing(Stamp(clusters));
  for (const v1::LegCluster& c : clusters.clusters()) {
    auto* e = AddEntity(Stamp(clusters), clusters.frame_id(), absl::StrCat("cluster/", c.id()), &u);
    AddDisc(c.x_m(), c.y_m(), std::max(0.05, c.width_m()), c.is_leg() ? kLegOrange : kClutterGrey,
            e);
  }
  return u;
}

foxglove::SceneUpdate FoxgloveTarget(const v1::TargetLock& lock) {
  foxglove::SceneUpdate u = Replacing(Stamp(lock));
  const v1::LockState s = lock.state();
  if (s != v1::LOCK_STATE_LOCKED && s != v1::LOCK_STATE_OCCLUDED && s != v1::LOCK_STATE_SEARCHING)
    return u;
  auto* e = AddEntity(Stamp(lock), lock.frame_id(), "target", &u);
  AddDisc(lock.x_m(), lock.y_m(), 0.8, s == v1::LOCK_STATE_LOCKED ? kLockedGreen : kUnsureAmber, e);
  AddLabel(
      lock.x_m(), lock.y_m(), kPersonHeightM + 0.4,
      absl::StrCat(v1::LockState_Name(s).substr(sizeof("LOCK_STATE_") - 1), " ", lock.track_id()),
      e);
  return u;
}

foxglove::SceneUpdate FoxgloveStopZone(const v1::VelocitySetpoint& setpoint, double stop_radius_m) {
  foxglove::SceneUpdate u = Replacing(Stamp(setpoint));
  auto* e = AddEntity(Stamp(setpoint), setpoint.frame_id(), "stop_zone", &u);
  const bool held = setpoint.linear_mps() == 0 && setpoint.angular_radps() == 0;
  AddDisc(0, 0, 2 * stop_radius_m, held ? kStopRed : kFreeGreen, e);
  return u;
}

}  // namespace legd::recording
