#include "server/following/detour_planner.h"

#include <algorithm>
#include <cmath>

namespace legd::following {
namespace {

// Ranks a move with no known free path to the target after every one that
// has one.
constexpr double kUnreachableM = 100;
// Among moves that leave the robot equally near its place, the gentlest:
// metres of cost per unit of curvature changed (arcs) or per radian turned.
constexpr double kGentlenessM = 0.02;

}  // namespace

DetourPlanner::Config DetourPlanner::Config::From(const v1::FollowingControllerConfig& c) {
  Config d;
  d.enabled = c.detour();
  d.safe_distance_m = c.safe_distance_m();
  d.max_linear_mps = c.max_linear_mps();
  d.search = c.detour_planner();
  return d;
}

double DetourPlanner::Bearing(const FollowTarget& target, Surroundings& around) const {
  const double d = std::hypot(target.x_m, target.y_m);
  const double theta = std::atan2(target.y_m, target.x_m);
  const double gap = d - cfg_.safe_distance_m;
  const double carrot = cfg_.search.carrot_m();
  if (!cfg_.enabled || gap <= carrot) return theta;
  if (around.path().FreeLength(0, true, theta) >= gap) return theta;
  // Something stands between the robot and its place: aim at the point a
  // carrot's length out that is nearest along the navigation field.
  const NavigationField& nav = around.field();
  double best = nav.DistanceM(carrot * std::cos(theta), carrot * std::sin(theta)) -
                cfg_.search.carrot_gain_m();
  double heading = theta;
  const int headings = static_cast<int>(cfg_.search.carrot_headings());
  for (int i = 0; i < headings; ++i) {
    const double h = -M_PI + 2 * M_PI * i / headings;
    const double n = nav.DistanceM(carrot * std::cos(h), carrot * std::sin(h));
    if (n < best) {
      best = n;
      heading = h;
    }
  }
  return heading;
}

double DetourPlanner::Remaining(Surroundings& around, const FollowTarget& target, double x,
                                double y) const {
  // The path distance round obstacles to within L_s of the target; where no
  // free path is known, the straight distance to the place (on the line to
  // the target, L_s short of it), ranked after every move that has one.
  const double n = around.field().DistanceM(x, y);
  if (std::isfinite(n)) return n;
  const double d = std::hypot(target.x_m, target.y_m);
  const double k = d > 1e-9 ? std::max(0.0, d - cfg_.safe_distance_m) / d : 0.0;
  return kUnreachableM + std::hypot(target.x_m * k - x, target.y_m * k - y);
}

DetourPlanner::Detour DetourPlanner::BestArc(Surroundings& around, double model_curvature_per_m,
                                             double v_mps, const FollowTarget& target,
                                             double* cost) const {
  // An arc at the speed the robot has now, as far as it is free, judged by
  // where it leaves the robot after the horizon.
  const double horizon_s = cfg_.search.horizon_s();
  const auto arc = [&](double c, Detour* out) {
    const double free = around.path().FreeLength(c, true);
    const double speed = std::min(v_mps, around.SpeedCap(free, cfg_.max_linear_mps));
    // Travel within the horizon, never past the free length.
    const double s = std::min(speed * horizon_s, free);
    double ex = s, ey = 0;
    if (std::abs(c) > 1e-9) {
      ex = std::sin(c * s) / c;
      ey = (1 - std::cos(c * s)) / c;
    }
    *out = {speed, c, 0};
    return Remaining(around, target, ex, ey) + kGentlenessM * std::abs(c - model_curvature_per_m);
  };
  Detour best;
  *cost = arc(model_curvature_per_m, &best);
  const int arcs = static_cast<int>(cfg_.search.arcs());
  const double max_c = cfg_.search.max_curvature_per_m();
  for (int i = 0; i < arcs; ++i) {
    Detour candidate;
    const double c = arc(-max_c + 2 * max_c * i / (arcs - 1), &candidate);
    if (candidate.speed_mps > 0 && c < *cost) {
      *cost = c;
      best = candidate;
    }
  }
  return best;
}

std::optional<DetourPlanner::Detour> DetourPlanner::BestTurn(Surroundings& around,
                                                             const FollowTarget& target,
                                                             double cost_to_beat) const {
  std::optional<Detour> turn;
  double best_cost = cost_to_beat;
  const int headings = static_cast<int>(cfg_.search.turn_headings());
  const double horizon_s = cfg_.search.horizon_s();
  const double step_m = cfg_.search.grid_resolution_m();
  for (int i = 1; i < headings; ++i) {
    const double heading = -M_PI + 2 * M_PI * i / headings;
    if (std::abs(heading) < 1e-9) continue;
    const double free = around.path().FreeLength(0, true, heading);
    // Judged at the speed it would allow, not at the creep the robot is at,
    // and by a whole horizon's drive after the turn: counting the turn's
    // time against the horizon, no turn past 90° (over 1 s at 1.5 rad/s)
    // could ever win, and a robot whose way round a post lay on the post's
    // far side crept at it for seconds (docs/following.md, 2026-12-18).
    const double speed = around.SpeedCap(free, cfg_.max_linear_mps);
    const double s = std::min(speed * horizon_s, free);
    // The nearest the way along the heading comes to the target's place:
    // the robot turns again on the way, so a long drive past the best
    // point (say, sideways past the post) is no worse than stopping there.
    double cost = Remaining(around, target, s * std::cos(heading), s * std::sin(heading));
    for (double r = step_m; r < s; r += step_m) {
      cost =
          std::min(cost, Remaining(around, target, r * std::cos(heading), r * std::sin(heading)));
    }
    cost += kGentlenessM * std::abs(heading);
    if (cost < best_cost) {
      best_cost = cost;
      turn = Detour{0, 0, heading};
    }
  }
  return turn;
}

std::optional<DetourPlanner::Detour> DetourPlanner::Choose(Surroundings& around,
                                                           const FollowTarget& target,
                                                           double model_curvature_per_m,
                                                           double v_mps, double cap_mps) const {
  double best_cost;
  const Detour best = BestArc(around, model_curvature_per_m, v_mps, target, &best_cost);
  // Only for a real gain: the robot would weave for nothing.
  const auto worth_it = [&]() -> std::optional<Detour> {
    if (best.speed_mps > cap_mps + cfg_.search.min_gain_mps()) return best;
    return std::nullopt;
  };
  if (best.speed_mps >= std::min(cfg_.search.min_arc_speed_mps(), v_mps)) return worth_it();
  // Every arc forward is (nearly) blocked: turn in place towards the best
  // way out first, then straight (a circle turns freely) — if that gets the
  // robot at least min_turn_gain_m nearer its place than creeping or waiting.
  const std::optional<Detour> turn = BestTurn(
      around, target,
      std::min(best_cost, Remaining(around, target, 0, 0)) - cfg_.search.min_turn_gain_m());
  return turn ? turn : worth_it();
}

}  // namespace legd::following
