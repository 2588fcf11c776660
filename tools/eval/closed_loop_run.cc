#include "tools/eval/closed_loop_run.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "server/following/follower.h"
#include "server/model_store/model_file.h"
#include "server/pipeline/perception_pipeline.h"
#include "sim/sim_session.h"

namespace legd::eval {
namespace {

// Whom is a position nearest to? The simulated person's id.
uint32_t NearestPerson(const sim::World& world, sim::Vec2 at) {
  double best = 1e18;
  uint32_t who = 0;
  for (const auto& p : world.people()) {
    const double d = sim::Norm(p.position() - at);
    if (d < best) {
      best = d;
      who = p.id();
    }
  }
  return who;
}

// Every simulated person as a confirmed track with its true position and
// velocity (track id = person id).
std::vector<tracking::TrackedPerson> TruePeople(const sim::World& world, const Rigid2& robot) {
  std::vector<tracking::TrackedPerson> out;
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  for (const auto& p : world.people()) {
    tracking::TrackedPerson t;
    t.id = p.id();
    t.state = tracking::PersonState::kConfirmed;
    t.x = p.position().x;
    t.y = p.position().y;
    t.vx = p.speed() * std::cos(p.heading());
    t.vy = p.speed() * std::sin(p.heading());
    t.sensor_x = c * (t.x - robot.x) + s * (t.y - robot.y);
    t.sensor_y = -s * (t.x - robot.x) + c * (t.y - robot.y);
    t.confidence = 1;
    t.legs = 2;
    out.push_back(t);
  }
  return out;
}

// Fewer beams on the target than this and it is hidden: too few for a leg
// cluster (the segmenter's minimum is 3 points).
constexpr int kSeenBeams = 3;

}  // namespace

absl::StatusOr<ClosedLoopResult> RunClosedLoop(const v1::Scenario& scenario, uint32_t seed,
                                               double duration_s, const v1::DaemonConfig& config,
                                               double lock_after_s, bool ground_truth_people) {
  ASSIGN_OR_RETURN(auto classifier,
                   model_store::LoadLegClassifier(config.perception().classifier()));
  pipeline::PerceptionPipeline pipeline(config.perception(), config.tracker(),
                                        std::move(classifier));
  v1::FollowingConfig following = config.following();
  following.set_enabled_on_start(true);
  // The simulated LiDAR sits at the base origin (scenario.proto RobotSpec).
  following::Follower follower(following, Rigid2{});
  sim::SimSession session(scenario, seed);
  const uint32_t target_id = scenario.target_id();
  const double ls = following.controller().safe_distance_m();
  ClosedLoopResult r;
  bool started = false, lock_requested = false;
  int off_target_run = 0;
  int hidden_run = 0;
  const auto end_hidden_run = [&] {
    const double s = hidden_run * session.scan_period_s();
    r.longest_hidden_s = std::max(r.longest_hidden_s, s);
    r.hidden_over_1s += s >= 1.0;
    hidden_run = 0;
  };
  const int n = static_cast<int>(duration_s / session.scan_period_s());
  for (int i = 0; i < n; ++i) {
    const sim::SimScan s = session.Next();
    const auto scan = sim::ToLaserScan(s, i, scenario.lidar().max_range_m());
    auto out = pipeline.Process(scan, Rigid2{s.robot.x, s.robot.y, s.robot.yaw});
    if (ground_truth_people) out.people = TruePeople(session.world(), s.robot);
    const auto f = follower.Step(scan.acquisition_time, out.people, scan, s.robot);
    for (const auto& e : f.events) r.events.push_back(e);
    sim::Vec2 target{};
    for (const auto& p : session.world().people()) {
      if (p.id() == target_id) target = p.position();
    }
    if (!lock_requested && i * session.scan_period_s() >= lock_after_s) {
      // The confirmed track nearest the target, within 0.5 m, as a user
      // would pick it (in a crowd someone else may be within 0.5 m too).
      const tracking::TrackedPerson* pick = nullptr;
      double pick_d = 0.5;
      for (const auto& p : out.people) {
        const double d = std::hypot(p.x - target.x, p.y - target.y);
        if (p.state == tracking::PersonState::kConfirmed && d < pick_d) {
          pick = &p;
          pick_d = d;
        }
      }
      std::vector<following::LockEvent> ev;
      if (pick != nullptr && follower.Lock(pick->id, &ev).ok()) {
        lock_requested = true;
        r.events.insert(r.events.end(), ev.begin(), ev.end());
      }
    }
    session.world().SetWheelSpeeds(f.setpoint.left_wheel_mps, f.setpoint.right_wheel_mps);
    ++r.scans;
    const sim::Vec2 robot{s.robot.x, s.robot.y};
    for (const auto& p : session.world().people()) {
      // The robot must never drive closer than 0.5 m to anyone; a scripted
      // walker may still walk into it while it stands.
      if (std::abs(f.setpoint.linear_mps) > 0.05) {
        r.closest_to_anyone_m = std::min(r.closest_to_anyone_m, sim::Norm(p.position() - robot));
      }
    }
    const sim::Vec2 e = target - robot;
    for (const auto& p : session.world().people()) {
      if (p.id() == target_id) continue;
      const double u = sim::Dot(p.position() - robot, e) / std::max(sim::Dot(e, e), 1e-9);
      if (u > 0 && u < 1 && sim::PointSegmentDistance(p.position(), robot, target) < 0.3)
        ++r.between;
    }
    const auto hits = s.hits.find(target_id);
    if (hits == s.hits.end() || hits->second < kSeenBeams) {
      ++hidden_run;
    } else {
      end_hidden_run();
    }
    const double d = sim::Norm(e);
    const bool in = d >= ls - 0.3 && d <= ls + 0.7;
    started |= r.locked > 0 && in;
    if (started) {
      ++r.judged;
      r.in_band += in;
    }
    if (f.lock.state == following::LockState::kLocked) {
      ++r.locked;
      const uint32_t nearest = NearestPerson(session.world(), sim::Vec2{f.lock.x, f.lock.y});
      const bool on_target = nearest == target_id;
      if (!on_target && r.first_off_target_scan < 0) {
        r.first_off_target_scan = i;
        r.first_off_target_person = nearest;
      }
      r.locked_on_target += on_target;
      off_target_run = on_target ? 0 : off_target_run + 1;
      r.longest_off_target_scans = std::max(r.longest_off_target_scans, off_target_run);
    }
    if (f.lock.state == following::LockState::kLost && r.lost_at_scan < 0) r.lost_at_scan = i;
  }
  end_hidden_run();
  return r;
}

void PrintClosedLoop(const ClosedLoopResult& r, const std::string& label, std::ostream& out) {
  out << absl::StrFormat(
      "%s: %d scans, in band %d/%d (%.1f %%), locked %d (on target %d, at most %d in a row "
      "elsewhere%s), %s, "
      "closest %.2f m, someone between robot and target in %d scans, target hidden at most %.1f s "
      "(%d times 1 s or more), %zu lock events\n",
      label, r.scans, r.in_band, r.judged, 100.0 * r.in_band_fraction(), r.locked,
      r.locked_on_target, r.longest_off_target_scans,
      r.first_off_target_scan < 0
          ? std::string()
          : absl::StrFormat(", first at scan %d on person %d", r.first_off_target_scan,
                            r.first_off_target_person),
      r.lost_at_scan < 0 ? std::string("never lost")
                         : absl::StrFormat("lost at scan %d", r.lost_at_scan),
      r.closest_to_anyone_m, r.between, r.longest_hidden_s, r.hidden_over_1s, r.events.size());
  for (const auto& e : r.events) {
    out << absl::StrFormat("  %s track %d (was %d): %s\n", following::LockEventName(e.kind),
                           e.track_id, e.previous_track_id, e.reason);
  }
}

}  // namespace legd::eval
