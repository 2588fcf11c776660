#include "server/tracking/people_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "server/tracking/hungarian.h"

namespace legd::tracking {
namespace {

constexpr double kMaxLegStdM = 0.9;      // leg_tracker's max_std
constexpr double kStaticRadiusM = 0.15;  // a leg that stays within this stands still

struct Point2 {
  double x, y;
};

// The sensor frame → fixed frame transform of a pose, its rotation computed
// once for all the points of a scan.
class ToFixed {
 public:
  explicit ToFixed(const Rigid2& p) : p_(p), c_(std::cos(p.yaw)), s_(std::sin(p.yaw)) {}
  Point2 operator()(double x, double y) const {
    return {p_.x + c_ * x - s_ * y, p_.y + s_ * x + c_ * y};
  }

 private:
  Rigid2 p_;
  double c_, s_;
};

Point2 ToSensor(const Rigid2& p, double x, double y) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double dx = x - p.x, dy = y - p.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace

struct PeopleTracker::LegTrack {
  uint64_t id;
  ConstantVelocityKalman kf;
  double birth_x, birth_y;
  double confidence;
  absl::Time last_seen;
  absl::Time born;  // first seen
  int hits = 1;
  bool matched_now = true;
  int detection = -1;  // index of this scan's detection, or -1
  uint64_t owner = 0;  // person id, 0 = free
  bool was_owned = false;
  // The map at its birth place just before it was born: re-detected
  // clutter is born where the map already holds it occupied.
  double birth_log_odds = 0;
  // Where it last moved kStaticRadiusM from, and when.
  double anchor_x = 0, anchor_y = 0;
  absl::Time anchor_time = absl::UnixEpoch();
  // Its filtered position when last seen.
  double seen_x = 0, seen_y = 0;
};

struct PeopleTracker::Person {
  uint64_t id;
  ConstantVelocityKalman kf;
  std::vector<LegTrack*> legs;
  absl::Time last_update;
  int updates = 1;
  bool occluded = false;
  // Started on appearance alone (standing pairs) and not yet seen to move:
  // it expires, so furniture the classifier takes for legs is not a
  // person for ever.
  bool unproven = false;
  double start_x = 0, start_y = 0;
  absl::Time started = absl::UnixEpoch();
};

PeopleTracker::PeopleTracker(const v1::TrackerConfig& c)
    : cfg_(c),
      map_(c.map_resolution_m(), c.map_size_m(), c.map_hit_log_odds(), c.map_free_log_odds(),
           c.map_clamp_log_odds()) {}

PeopleTracker::~PeopleTracker() = default;

bool PeopleTracker::OldEnough(const LegTrack& l, absl::Time time) const {
  return l.hits >= 2 && absl::ToDoubleSeconds(time - l.born) >= cfg_.min_leg_age_s();
}

bool PeopleTracker::Confirmed(const Person& p, absl::Time time) const {
  return absl::ToDoubleSeconds(time - p.started) >= cfg_.confirm_s();
}

size_t PeopleTracker::num_leg_tracks() const { return legs_.size(); }
size_t PeopleTracker::num_people() const { return people_.size(); }

double PeopleTracker::MapLogOdds(double fx, double fy) const {
  return map_.MaxLogOdds(fx, fy, 0.5 * cfg_.map_resolution_m());
}

bool PeopleTracker::Occluded(double fx, double fy, const LaserScan& scan,
                             const Rigid2& pose) const {
  const Point2 s = ToSensor(pose, fx, fy);
  const double r = std::hypot(s.x, s.y);
  if (r < 1e-6 || scan.ranges_m.empty() || scan.angle_increment_rad == 0) return false;
  const double beam = (std::atan2(s.y, s.x) - scan.angle_min_rad) / scan.angle_increment_rad;
  // Half a typical person width either side of the bearing.
  const int half =
      static_cast<int>(std::ceil(std::atan2(0.15, r) / std::abs(scan.angle_increment_rad)));
  const int centre = static_cast<int>(std::lround(beam));
  const int n = static_cast<int>(scan.ranges_m.size());
  for (int b = centre - half; b <= centre + half; ++b) {
    if (b < 0 || b >= n) continue;
    const float range = scan.ranges_m[b];
    if (scan.IsValidRange(range) && range < r - cfg_.occlusion_margin_m()) return true;
  }
  return false;
}

std::vector<TrackedPerson> PeopleTracker::Update(absl::Time time, const LaserScan& scan,
                                                 const std::vector<LegDetection>& dets,
                                                 const std::optional<Rigid2>& pose_in) {
  const Rigid2 pose = pose_in.value_or(Rigid2{});
  // Scans of several LiDARs can arrive out of their stamps' order by a
  // few milliseconds: one stamped before the last is taken at the last
  // one's time, so no track is ever predicted backwards.
  if (last_time_ && time < *last_time_) time = *last_time_;
  const double dt = last_time_ ? absl::ToDoubleSeconds(time - *last_time_) : 0.0;
  last_time_ = time;
  for (auto& l : legs_) {
    l->kf.Predict(dt);
    l->matched_now = false;
    l->detection = -1;
  }
  for (auto& p : people_) p->kf.Predict(dt);
  AssociateLegs(time, dets, pose);
  DropLostLegs(time, scan, pose);
  AssignLegsToPeople(time);
  UpdatePeople(time, scan, pose);
  StartPeople(time);
  LearnMap(scan, dets, pose);
  return Report(time, pose, dets);
}

void PeopleTracker::AssociateLegs(absl::Time time, const std::vector<LegDetection>& dets,
                                  const Rigid2& pose) {
  std::vector<Point2> fixed(dets.size());
  const ToFixed to_fixed(pose);
  for (size_t j = 0; j < dets.size(); ++j) fixed[j] = to_fixed(dets[j].x, dets[j].y);
  const double gate = cfg_.leg_gate_mahalanobis();
  const bool person_term = cfg_.person_leg_spread_m() > 0;
  // Each leg track's person (its owner), if it has one: its prediction is
  // the second half of the cost.
  std::vector<const Person*> person_of(legs_.size(), nullptr);
  for (size_t i = 0; i < legs_.size(); ++i) {
    for (const auto& p : people_) {
      if (p->id == legs_[i]->owner) person_of[i] = p.get();
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd cost(legs_.size(), dets.size());
  const double spread = cfg_.leg_association_spread_m();
  for (size_t i = 0; i < legs_.size(); ++i) {
    const ConstantVelocityKalman& kf = legs_[i]->kf;
    // Beyond gate · sqrt(trace S) a cluster is outside the gate, whatever
    // the direction (the largest eigenvalue is below the trace), so most
    // pairs are rejected without the full distance; the margin covers
    // rounding, so the gate's decisions are the full distance's.
    const double reject_d2 = gate * gate * kf.InnovationTrace(spread) * (1 + 1e-9);
    for (size_t j = 0; j < dets.size(); ++j) {
      const double dx = fixed[j].x - kf.x(), dy = fixed[j].y - kf.y();
      if (dx * dx + dy * dy > reject_d2) {
        cost(i, j) = nan;
        continue;
      }
      const double m = kf.Mahalanobis(fixed[j].x, fixed[j].y, spread);
      if (m > gate) {
        cost(i, j) = nan;
        continue;
      }
      if (!person_term) {
        cost(i, j) = m;
        continue;
      }
      if (person_of[i] == nullptr) {
        cost(i, j) = m + cfg_.free_leg_person_cost();
        continue;
      }
      const Person& p = *person_of[i];
      const double beyond_reach =
          std::max(0.0, std::hypot(fixed[j].x - p.kf.x(), fixed[j].y - p.kf.y()) -
                            cfg_.person_leg_reach_m());
      const double mp = beyond_reach / (p.kf.PositionStd() + cfg_.person_leg_spread_m());
      cost(i, j) = mp <= gate ? m + mp : nan;
    }
  }
  std::vector<bool> det_used(dets.size(), false);
  // Leaving a track or a cluster unmatched costs half the gate (plus half a
  // free leg's person cost), so any free pair within the gate beats leaving
  // both alone, but no track is forced onto a far cluster just to match one
  // more pair: a hidden leg, coasting with a wide covariance, took a
  // passer-by's leg from that leg's own track when the most pairs came
  // first (docs/tracking.md).
  const double miss = 0.5 * (gate + (person_term ? cfg_.free_leg_person_cost() : 0.0));
  for (const auto& [i, j] : SolveAssignmentWithMisses(cost, miss, miss)) {
    LegTrack& l = *legs_[i];
    l.kf.Update(fixed[j].x, fixed[j].y);
    const double a = cfg_.leg_confidence_rate();
    l.confidence = (1 - a) * l.confidence + a * dets[j].score;
    l.last_seen = time;
    l.seen_x = l.kf.x();
    l.seen_y = l.kf.y();
    if (std::hypot(l.kf.x() - l.anchor_x, l.kf.y() - l.anchor_y) > kStaticRadiusM) {
      l.anchor_x = l.kf.x();
      l.anchor_y = l.kf.y();
      l.anchor_time = time;
    }
    ++l.hits;
    l.matched_now = true;
    l.detection = static_cast<int>(j);
    det_used[j] = true;
  }
  for (size_t j = 0; j < dets.size(); ++j) {
    if (det_used[j]) continue;
    auto l = std::make_unique<LegTrack>(
        LegTrack{next_leg_id_++,
                 ConstantVelocityKalman(fixed[j].x, fixed[j].y, cfg_.leg_acceleration_noise_mps2(),
                                        cfg_.leg_measurement_noise_m()),
                 fixed[j].x, fixed[j].y, dets[j].score, time, time});
    l->detection = static_cast<int>(j);
    l->birth_log_odds = MapLogOdds(fixed[j].x, fixed[j].y);
    l->anchor_x = fixed[j].x;
    l->anchor_y = fixed[j].y;
    l->anchor_time = time;
    l->seen_x = fixed[j].x;
    l->seen_y = fixed[j].y;
    legs_.push_back(std::move(l));
  }
}

void PeopleTracker::DropLostLegs(absl::Time time, const LaserScan& scan, const Rigid2& pose) {
  for (auto& l : legs_) {
    if (l->matched_now) continue;
    const double unseen = absl::ToDoubleSeconds(time - l->last_seen);
    const double limit = Occluded(l->kf.x(), l->kf.y(), scan, pose)
                             ? cfg_.leg_occluded_max_coast_s()
                             : cfg_.leg_max_coast_s();
    if (unseen > limit || l->kf.PositionStd() > kMaxLegStdM) l->hits = -1;  // mark dead
  }
  for (auto& p : people_) {
    p->legs.erase(
        std::remove_if(p->legs.begin(), p->legs.end(), [](LegTrack* l) { return l->hits < 0; }),
        p->legs.end());
  }
  legs_.erase(std::remove_if(legs_.begin(), legs_.end(), [](const auto& l) { return l->hits < 0; }),
              legs_.end());
}

void PeopleTracker::AssignLegsToPeople(absl::Time time) {
  const double pair_d = cfg_.max_leg_pairing_distance_m();
  // Within kStaticRadiusM for at least `s` seconds (0: never, the rule off).
  const auto still_for = [&](const LegTrack& l, double s) {
    return s > 0 && absl::ToDoubleSeconds(time - l.anchor_time) >= s;
  };
  const auto static_doubted = [&](const LegTrack& l) {
    return l.confidence < cfg_.min_leg_confidence_to_keep() &&
           still_for(l, cfg_.release_static_doubted_leg_s());
  };
  // Still on a cell the map learned occupied while no one owned it.
  const auto on_clutter = [&](const LegTrack& l) {
    return still_for(l, cfg_.release_leg_on_clutter_s()) &&
           MapLogOdds(l.kf.x(), l.kf.y()) >= cfg_.map_occupied_log_odds();
  };
  for (auto& p : people_) {
    std::vector<LegTrack*> kept;
    for (LegTrack* l : p->legs) {
      if (std::hypot(l->kf.x() - p->kf.x(), l->kf.y() - p->kf.y()) <= pair_d &&
          !static_doubted(*l) && !on_clutter(*l)) {
        kept.push_back(l);
      } else {
        l->owner = 0;
      }
    }
    if (kept.size() == 2 &&
        std::hypot(kept[0]->kf.x() - kept[1]->kf.x(), kept[0]->kf.y() - kept[1]->kf.y()) >
            cfg_.max_leg_separation_m()) {
      // Two legs farther apart than one person's can be: one is someone
      // else's now (a coasting leg track that re-acquired a passer-by's
      // leg). Let go of the faster: the stray moves with its new owner or
      // still carries the jump, while a walker's own legs take turns to
      // stand. Dropping a swinging leg by mistake costs little: it is within
      // reach and adopted again.
      const auto speed = [](const LegTrack* l) { return std::hypot(l->kf.vx(), l->kf.vy()); };
      const int drop = speed(kept[0]) > speed(kept[1]) ? 0 : 1;
      kept[drop]->owner = 0;
      kept.erase(kept.begin() + drop);
    }
    p->legs = kept;
  }
  std::sort(people_.begin(), people_.end(),
            [](const auto& a, const auto& b) { return a->updates > b->updates; });
  for (auto& p : people_) {
    while (p->legs.size() < 2) {
      LegTrack* best = nullptr;
      // The search widens with the person's uncertainty while it coasts.
      double best_d = cfg_.person_leg_radius_m() + p->kf.PositionStd();
      // A confirmed person may adopt a leg the classifier doubts (a close leg
      // with many noisy points, a far one with few): its track is the
      // evidence. Never one in a persistently occupied cell, nor one that
      // stands still and scores near zero (a chair leg).
      const bool confirmed = Confirmed(*p, time);
      for (auto& l : legs_) {
        if (l->owner != 0 || !l->matched_now || static_doubted(*l) || on_clutter(*l)) continue;
        if (l->confidence < cfg_.min_leg_confidence() &&
            (!confirmed || l->confidence < cfg_.min_leg_confidence_to_keep() ||
             MapLogOdds(l->kf.x(), l->kf.y()) >= cfg_.map_occupied_log_odds())) {
          continue;
        }
        const double d = std::hypot(l->kf.x() - p->kf.x(), l->kf.y() - p->kf.y());
        if (d <= best_d) {
          best_d = d;
          best = l.get();
        }
      }
      if (best == nullptr) break;
      best->owner = p->id;
      best->was_owned = true;
      p->legs.push_back(best);
    }
  }
}

void PeopleTracker::UpdatePeople(absl::Time time, const LaserScan& scan, const Rigid2& pose) {
  for (auto& p : people_) {
    // Measured by the legs seen in this scan only: a hidden leg's track
    // coasts on with its own (swing) velocity, and averaging its estimate
    // in dragged the person after it — and after whichever passer-by's leg
    // that track took next (docs/tracking.md).
    double sx = 0, sy = 0;
    int seen = 0;
    for (LegTrack* l : p->legs) {
      if (!l->matched_now) continue;
      sx += l->kf.x();
      sy += l->kf.y();
      ++seen;
    }
    // A leg hidden for a scan or two (merged with another's leg, behind
    // the other leg) still counts where it was last seen: the seen leg
    // alone is the centre give or take half a stride, and the person lagged
    // behind on its standing leg until a passer-by's swinging leg, landing
    // just ahead of the lagging estimate, looked more like the target's
    // (`crossing`).
    if (seen == 1 && p->legs.size() == 2) {
      const LegTrack* hidden = p->legs[0]->matched_now ? p->legs[1] : p->legs[0];
      if (absl::ToDoubleSeconds(time - hidden->last_seen) <= cfg_.hidden_leg_memory_s()) {
        sx += hidden->seen_x;
        sy += hidden->seen_y;
        ++seen;
      }
    }
    if (seen > 0) {
      p->kf.Update(sx / seen, sy / seen);
      p->last_update = time;
      ++p->updates;
      p->occluded = false;
    } else {
      // Once hidden since its last update, a person keeps the longer
      // occlusion allowance even after its prediction leaves the shadow:
      // it may still be walking out of it.
      p->occluded = p->occluded || Occluded(p->kf.x(), p->kf.y(), scan, pose);
    }
  }
  // Deletion, and duplicates (one person tracked twice): the younger goes.
  for (auto& p : people_) {
    const double unseen = absl::ToDoubleSeconds(time - p->last_update);
    const double limit =
        p->occluded ? cfg_.person_occluded_max_coast_s() : cfg_.person_max_coast_s();
    if (unseen > limit) p->updates = -1;
    if (p->unproven) {
      if (std::hypot(p->kf.x() - p->start_x, p->kf.y() - p->start_y) >=
          cfg_.min_travel_to_start_m()) {
        p->unproven = false;
      } else if (absl::ToDoubleSeconds(time - p->started) > cfg_.max_unproven_standing_s()) {
        p->updates = -1;
      }
    }
  }
  // Two people on one spot are one person twice only if their legs could
  // be one person's: two people passing close hold three or four leg tracks
  // between them, and deleting the younger handed its legs to the other
  // (`crossing`: the target's person took the interferer's leg and slid
  // half-way onto the interferer).
  for (size_t a = 0; a < people_.size(); ++a) {
    for (size_t b = a + 1; b < people_.size(); ++b) {
      if (people_[a]->updates < 0 || people_[b]->updates < 0) continue;
      if (people_[a]->legs.size() + people_[b]->legs.size() > 2) continue;
      if (std::hypot(people_[a]->kf.x() - people_[b]->kf.x(),
                     people_[a]->kf.y() - people_[b]->kf.y()) < 0.3) {
        people_[b]->updates = -1;  // sorted by updates: b is younger or equal
      }
    }
  }
  for (auto& p : people_) {
    if (p->updates >= 0) continue;
    for (LegTrack* l : p->legs) l->owner = 0;
  }
  people_.erase(
      std::remove_if(people_.begin(), people_.end(), [](const auto& p) { return p->updates < 0; }),
      people_.end());
}

bool PeopleTracker::NearPerson(double x, double y) const {
  for (const auto& p : people_) {
    if (std::hypot(p->kf.x() - x, p->kf.y() - y) < cfg_.person_leg_radius_m()) return true;
  }
  return false;
}

struct PeopleTracker::LegPair {
  double d;
  size_t a, b;
};

std::vector<PeopleTracker::LegPair> PeopleTracker::ClosePairs(const std::vector<LegTrack*>& legs,
                                                              double max_d) {
  std::vector<LegPair> out;
  for (size_t a = 0; a < legs.size(); ++a) {
    for (size_t b = a + 1; b < legs.size(); ++b) {
      const double d =
          std::hypot(legs[a]->kf.x() - legs[b]->kf.x(), legs[a]->kf.y() - legs[b]->kf.y());
      if (d <= max_d) out.push_back({d, a, b});
    }
  }
  std::sort(out.begin(), out.end(), [](const LegPair& x, const LegPair& y) { return x.d < y.d; });
  return out;
}

void PeopleTracker::StartPerson(const std::vector<LegTrack*>& legs, bool unproven,
                                absl::Time time) {
  double sx = 0, sy = 0;
  for (LegTrack* l : legs) {
    sx += l->kf.x();
    sy += l->kf.y();
  }
  auto p = std::make_unique<Person>(
      Person{next_person_id_++,
             ConstantVelocityKalman(sx / legs.size(), sy / legs.size(),
                                    cfg_.person_acceleration_noise_mps2(),
                                    cfg_.person_measurement_noise_m(), 0.8),
             legs, time});
  for (LegTrack* l : legs) {
    l->owner = p->id;
    l->was_owned = true;
  }
  p->unproven = unproven;
  p->start_x = p->kf.x();
  p->start_y = p->kf.y();
  p->started = time;
  people_.push_back(std::move(p));
}

void PeopleTracker::StartPeople(absl::Time time) {
  const auto eligible = [&](const LegTrack& l, bool* moved, bool* seen_free_out) {
    *moved = std::hypot(l.kf.x() - l.birth_x, l.kf.y() - l.birth_y) >= cfg_.min_travel_to_start_m();
    *seen_free_out = false;
    if (l.owner != 0 || !l.matched_now || l.confidence < cfg_.min_leg_confidence() ||
        !OldEnough(l, time)) {
      return false;
    }
    const double occ = MapLogOdds(l.kf.x(), l.kf.y());
    if (occ >= cfg_.map_occupied_log_odds()) return false;  // static clutter lives here
    const bool seen_free = cfg_.start_in_free_space() && occ <= cfg_.map_free_threshold_log_odds();
    *seen_free_out = seen_free;
    return *moved || seen_free;
  };
  std::vector<LegTrack*> cand;
  std::vector<bool> cand_strong;  // moved and seen free: enough for a single leg
  for (auto& l : legs_) {
    bool moved = false, free = false;
    if (eligible(*l, &moved, &free) && !NearPerson(l->kf.x(), l->kf.y())) {
      cand.push_back(l.get());
      cand_strong.push_back(moved && free);
    }
  }
  // Pairs that moved or stand where the map saw free space, closest first.
  std::vector<bool> taken(cand.size(), false);
  for (const auto& pc : ClosePairs(cand, cfg_.max_leg_pairing_distance_m())) {
    if (taken[pc.a] || taken[pc.b]) continue;
    taken[pc.a] = taken[pc.b] = true;
    StartPerson({cand[pc.a], cand[pc.b]}, false, time);
  }
  if (cfg_.start_standing_pairs()) StartStandingPairs(time);
  if (cfg_.allow_single_leg_start()) {
    for (size_t a = 0; a < cand.size(); ++a) {
      // One leg alone is weak evidence: a track hopping between two chair
      // legs "travels", and a flickering return can clear its own cell. So
      // it needs both: it moved, and into a place the map saw free.
      if (taken[a] || cand[a]->owner != 0 || !cand_strong[a] ||
          NearPerson(cand[a]->kf.x(), cand[a]->kf.y())) {
        continue;
      }
      StartPerson({cand[a]}, false, time);
    }
  }
}

void PeopleTracker::StartStandingPairs(absl::Time time) {
  // People who stand (the robot approaches, they wait): no motion, and
  // their cells fill as the robot looks. Appearance alone, both legs
  // confident, close together, and not born on known clutter.
  std::vector<LegTrack*> standing;
  for (auto& l : legs_) {
    if (l->owner != 0 || l->was_owned || !l->matched_now || !OldEnough(*l, time) ||
        l->confidence < cfg_.min_standing_leg_confidence() ||
        l->birth_log_odds >= cfg_.map_occupied_log_odds() || NearPerson(l->kf.x(), l->kf.y())) {
      continue;
    }
    standing.push_back(l.get());
  }
  for (const auto& pc : ClosePairs(standing, cfg_.max_standing_leg_separation_m())) {
    if (standing[pc.a]->owner != 0 || standing[pc.b]->owner != 0) continue;
    StartPerson({standing[pc.a], standing[pc.b]}, true, time);
  }
}

void PeopleTracker::LearnMap(const LaserScan& scan, const std::vector<LegDetection>& dets,
                             const Rigid2& pose) {
  std::vector<bool> person_beam(scan.ranges_m.size(), false);
  for (const auto& l : legs_) {
    if (l->owner == 0 || l->detection < 0) continue;
    for (int b : dets[l->detection].beams) {
      if (b >= 0 && b < static_cast<int>(person_beam.size())) person_beam[b] = true;
    }
  }
  // Beams past one full turn look where the first ones did; the map takes
  // one turn, which closes onto its first beam.
  const double inc = std::abs(scan.angle_increment_rad);
  const int turn = inc > 1e-6 ? static_cast<int>(std::lround(2 * M_PI / inc)) : 0;
  // (A "turn" of fewer than three beams has no wedges to close.)
  const bool full_turn = turn >= 3 && static_cast<int>(scan.ranges_m.size()) >= turn;
  std::vector<OccupancyGrid::Return> returns;
  returns.reserve(scan.ranges_m.size());
  const ToFixed to_fixed(pose);
  int first_beam = -1, previous_beam = -2;
  for (const auto& p : ValidPoints(scan)) {
    if (full_turn && p.beam >= turn) break;
    if (first_beam < 0) first_beam = p.beam;
    const Point2 f = to_fixed(p.x, p.y);
    returns.push_back({f.x, f.y, !person_beam[p.beam], p.beam == previous_beam + 1});
    previous_beam = p.beam;
  }
  if (full_turn && !returns.empty() && previous_beam == turn - 1 && first_beam == 0) {
    returns.front().joined = true;
  }
  map_.Recentre(pose.x, pose.y);
  map_.Integrate(pose.x, pose.y, returns, scan.angle_increment_rad, cfg_.map_max_ray_m());
}

void PeopleTracker::DescribeLegs(const Person& p, const std::vector<LegDetection>& dets,
                                 TrackedPerson* t) {
  const LegDetection* seen[2] = {nullptr, nullptr};
  for (const LegTrack* l : p.legs) {
    if (l->detection >= 0 && t->legs_seen < 2) seen[t->legs_seen++] = &dets[l->detection];
  }
  if (t->legs_seen == 0) return;
  t->leg_width_m = t->legs_seen == 2 ? (seen[0]->width_m + seen[1]->width_m) / 2 : seen[0]->width_m;
  // Each cluster feeds one leg track at most: two touching legs (or a coat)
  // are one cluster on one leg, legs_seen 1 with their joint width.
  if (t->legs_seen == 2) {
    t->leg_spacing_m = std::hypot(seen[0]->x - seen[1]->x, seen[0]->y - seen[1]->y);
  }
}

std::vector<TrackedPerson> PeopleTracker::Report(absl::Time time, const Rigid2& pose,
                                                 const std::vector<LegDetection>& dets) const {
  std::vector<TrackedPerson> out;
  for (const auto& p : people_) {
    if (!Confirmed(*p, time)) continue;
    // Kept for re-association, not reported: a person unseen for a while
    // with nothing in front of it has most likely gone (or was never there).
    if (!p->occluded &&
        absl::ToDoubleSeconds(time - p->last_update) > cfg_.person_report_unseen_s())
      continue;
    TrackedPerson t;
    t.id = p->id;
    t.state = p->occluded ? PersonState::kOccluded : PersonState::kConfirmed;
    t.updated = p->last_update == time;
    t.x = p->kf.x();
    t.y = p->kf.y();
    t.vx = p->kf.vx();
    t.vy = p->kf.vy();
    const Point2 s = ToSensor(pose, t.x, t.y);
    t.sensor_x = s.x;
    t.sensor_y = s.y;
    double conf = 0;
    for (LegTrack* l : p->legs) conf += l->confidence;
    t.legs = static_cast<int>(p->legs.size());
    t.confidence = p->legs.empty() ? 0.0 : std::min(1.0, conf / p->legs.size());
    DescribeLegs(*p, dets, &t);
    out.push_back(t);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

}  // namespace legd::tracking
