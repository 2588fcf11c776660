#include "client/frame_text.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "absl/time/time.h"
#include "google/protobuf/util/time_util.h"
#include "proto/proto_json.h"

namespace legd::client {
namespace {

using google::protobuf::util::TimeUtil;

// "#seq scan N frame_id hh:mm:ss.mmm" - what every line starts with.
template <typename Msg>
std::string Head(const Msg& m) {
  const absl::Time t = absl::FromUnixNanos(TimeUtil::TimestampToNanoseconds(m.acquisition_time()));
  return absl::StrCat("#", m.sequence(), " scan ", m.scan_sequence(), " ",
                      absl::FormatTime("%H:%M:%E3S", t, absl::UTCTimeZone()), " [", m.frame_id(),
                      "]");
}

}  // namespace

std::string FormatFrame(const v1::Scan& s) {
  int valid = 0;
  float nearest = INFINITY;
  for (float r : s.ranges_m()) {
    if (std::isnan(r)) continue;
    ++valid;
    nearest = std::min(nearest, r);
  }
  return absl::StrFormat(
      "%s %d beams (%d returns), %.2f..%.2f rad, nearest %.2f m", Head(s), s.ranges_m_size(), valid,
      s.angle_min_rad(),
      s.angle_min_rad() + s.angle_increment_rad() * std::max(0, s.ranges_m_size() - 1),
      valid > 0 ? nearest : NAN);
}

std::string FormatFrame(const v1::LegClusterFrame& f) {
  int legs = 0;
  std::string list;
  for (const auto& c : f.clusters()) {
    if (!c.is_leg()) continue;
    ++legs;
    absl::StrAppend(&list, absl::StrFormat(" (%.2f,%.2f s=%.2f)", c.x_m(), c.y_m(), c.score()));
  }
  return absl::StrFormat("%s %d clusters, %d legs:%s", Head(f), f.clusters_size(), legs, list);
}

std::string FormatFrame(const v1::TrackFrame& f) {
  std::string list;
  for (const auto& t : f.tracks()) {
    absl::StrAppend(&list, absl::StrFormat(" %d%s(%.2f,%.2f v=%.2f)", t.id(),
                                           t.state() == v1::TRACK_STATE_OCCLUDED ? "?" : "",
                                           t.x_m(), t.y_m(), std::hypot(t.vx_mps(), t.vy_mps())));
  }
  return absl::StrFormat("%s %d people:%s", Head(f), f.tracks_size(), list);
}

std::string FormatFrame(const v1::TargetLock& l) {
  std::string line =
      absl::StrCat(Head(l), " ", absl::StripPrefix(v1::LockState_Name(l.state()), "LOCK_STATE_"));
  if (l.state() == v1::LOCK_STATE_LOCKED || l.state() == v1::LOCK_STATE_OCCLUDED ||
      l.state() == v1::LOCK_STATE_SEARCHING) {
    absl::StrAppend(
        &line, absl::StrFormat(
                   " track %d at %.2f m %.1f deg (rate %.2f/%.1f rad/s, Lp %.2f/%.2f m)",
                   l.track_id(), l.range_m(), l.bearing_rad() * 180 / M_PI, l.bearing_rate_radps(),
                   l.bearing_rate_gate_radps(), l.displacement_m(), l.displacement_gate_m()));
  }
  if (l.has_last_event()) {
    absl::StrAppend(
        &line, " | event ", l.last_event().number(), " ",
        absl::StripPrefix(v1::LockEventKind_Name(l.last_event().kind()), "LOCK_EVENT_KIND_"));
  }
  absl::StrAppend(&line, l.following_enabled() ? " | following" : " | not following",
                  l.emergency_stop() ? " | E-STOP" : "");
  return line;
}

std::string FormatFrame(const v1::VelocitySetpoint& s) {
  return absl::StrFormat(
      "%s v %+.2f m/s w %+.2f rad/s | left %+.2f right %+.2f m/s (%s)", Head(s), s.linear_mps(),
      s.angular_radps(), s.left_wheel_mps(), s.right_wheel_mps(),
      absl::StripPrefix(v1::LimitReason_Name(s.limit_reason()), "LIMIT_REASON_"));
}

std::string FrameJson(const google::protobuf::Message& frame) { return ProtoJson(frame); }

}  // namespace legd::client
