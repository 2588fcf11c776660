#include "server/following/target_lock.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"

namespace legd::following {

namespace {

// The shortest time the bearing rate (Eq. 7) is taken over. Scans of one
// LiDAR are at least 20 ms apart (50 Hz), so it changes nothing for one;
// two unsynchronised LiDARs deliver frames a millisecond apart, whose
// viewpoints move the fused track by a few millimetres - over 1 ms that
// would read as a swap onto someone else.
constexpr double kMinRateSpanS = 0.01;

bool Confirmed(const tracking::TrackedPerson& p) {
  return p.state == tracking::PersonState::kConfirmed;
}
constexpr absl::Duration kOthersMemory = absl::Seconds(10);
// A track first seen this close to the locked target may be the target's
// own legs under a new id: the tracker can leave the target's person on
// something it passed (a leg-like post) while its walking legs start a new
// one. Such a track may re-acquire the lock (an explicit event); one first
// seen farther away is someone else. messy_indoor's splits were 0.5-0.6 m.
constexpr double kBesideTargetM = 0.6;
// The signature learns only while nobody else is this close to the target:
// a leg of a passer-by would teach it someone else's look.
constexpr double kSureAloneM = 1.0;
// A track's look: its leg width over the last fraction of a second, judged
// once this much of it is seen (a few scans, so one merged pair of legs
// does not decide, a coat taken over does); its gait over two strides.
constexpr double kLookWidthTauS = 0.25;
constexpr double kLookGaitTauS = 1.5;
constexpr double kLookMinS = 0.15;
constexpr double kLookGaitMinS = 1.0;
// The prediction extrapolates at most this long and this fast (a brisk walk).
constexpr double kMaxPredictionS = 3.0;
constexpr double kMaxPredictedMps = 2.0;
// A track let go of for its look must come this far inside the tolerance to
// be the target again.
constexpr double kLetGoFit = 0.5;

}  // namespace

const char* LockStateName(LockState s) {
  switch (s) {
    case LockState::kUnlocked:
      return "UNLOCKED";
    case LockState::kLocked:
      return "LOCKED";
    case LockState::kOccluded:
      return "OCCLUDED";
    case LockState::kLost:
      return "LOST";
    case LockState::kSearching:
      return "SEARCHING";
  }
  return "?";
}

const char* LockEventName(LockEvent::Kind k) {
  switch (k) {
    case LockEvent::Kind::kLocked:
      return "locked";
    case LockEvent::Kind::kReacquired:
      return "reacquired";
    case LockEvent::Kind::kOccluded:
      return "occluded";
    case LockEvent::Kind::kLost:
      return "lost";
    case LockEvent::Kind::kSearching:
      return "searching";
    case LockEvent::Kind::kReleased:
      return "released";
  }
  return "?";
}

void TargetLock::Enter(LockState s, absl::Time t) {
  if (status_.state != s) status_.since = t;
  // A mismatch is judged on one locked track, from its start.
  if (s != LockState::kLocked) mismatch_since_.reset();
  status_.state = s;
}

void TargetLock::Take(const tracking::TrackedPerson& p, absl::Time t) {
  status_.track_id = p.id;
  status_.x = status_.predicted_x = p.x;
  status_.y = status_.predicted_y = p.y;
  status_.vx = p.vx;
  status_.vy = p.vy;
  status_.sensor_x = p.sensor_x;
  status_.sensor_y = p.sensor_y;
  status_.range_m = std::hypot(p.sensor_x, p.sensor_y);
  status_.bearing_rad = std::atan2(p.sensor_y, p.sensor_x);
  last_seen_ = t;
  if (!mismatch_since_) fitted_ = {p.x, p.y, p.vx, p.vy, t};
}

absl::Status TargetLock::Lock(uint64_t track_id, const std::vector<tracking::TrackedPerson>& people,
                              absl::Time t, std::vector<LockEvent>* events) {
  for (const auto& p : people) {
    if (p.id == track_id && Confirmed(p)) {
      others_.clear();
      signature_.Reset();
      mismatch_since_.reset();
      let_go_.clear();
      Take(p, t);
      status_.bearing_rate_radps = status_.displacement_m = 0;
      Enter(LockState::kLocked, t);
      events->push_back({LockEvent::Kind::kLocked, p.id, 0, "requested"});
      return absl::OkStatus();
    }
  }
  return absl::NotFoundError(absl::StrFormat("no confirmed person with track id %d", track_id));
}

absl::Status TargetLock::LockNearest(const std::vector<tracking::TrackedPerson>& people,
                                     absl::Time t, std::vector<LockEvent>* events) {
  const tracking::TrackedPerson* best = nullptr;
  double best_range = cfg_.max_lock_range_m();
  for (const auto& p : people) {
    const double r = std::hypot(p.sensor_x, p.sensor_y);
    if (Confirmed(p) && r <= best_range) {
      best = &p;
      best_range = r;
    }
  }
  if (best == nullptr) {
    return absl::NotFoundError(
        absl::StrFormat("no confirmed person within %.1f m", cfg_.max_lock_range_m()));
  }
  others_.clear();
  signature_.Reset();
  mismatch_since_.reset();
  let_go_.clear();
  Take(*best, t);
  status_.bearing_rate_radps = status_.displacement_m = 0;
  Enter(LockState::kLocked, t);
  events->push_back(
      {LockEvent::Kind::kLocked, best->id, 0, absl::StrFormat("nearest, %.2f m", best_range)});
  return absl::OkStatus();
}

void TargetLock::Release(absl::Time t, std::vector<LockEvent>* events) {
  if (status_.state == LockState::kUnlocked) return;
  events->push_back({LockEvent::Kind::kReleased, status_.track_id, 0, "requested"});
  others_.clear();
  signature_.Reset();
  mismatch_since_.reset();
  let_go_.clear();
  status_ = LockStatus();
  status_.since = t;
}

void TargetLock::WatchLooks(absl::Time t, const std::vector<tracking::TrackedPerson>& people) {
  const double dt =
      last_update_ == absl::InfinitePast() ? 0.0 : absl::ToDoubleSeconds(t - last_update_);
  last_update_ = t;
  const double wide_above =
      SignatureReady() ? signature_.WideAbove() : std::numeric_limits<double>::infinity();
  for (const auto& p : people) {
    looks_.try_emplace(p.id, kLookWidthTauS, kLookGaitTauS).first->second.Add(p, dt, wide_above);
  }
  for (auto it = looks_.begin(); it != looks_.end();) {
    bool present = false;
    for (const auto& p : people) present |= p.id == it->first;
    it = present ? std::next(it) : looks_.erase(it);
  }
}

bool TargetLock::SignatureReady() const {
  return cfg_.use_signature() && signature_.Ready(cfg_.signature_learn_s());
}

bool TargetLock::LooksLikeTarget(const tracking::TrackedPerson& p, bool width_only,
                                 SignatureFit* fit) const {
  if (!SignatureReady()) return true;
  const auto look = looks_.find(p.id);
  // Too little seen of it yet to tell: not the target until it shows itself.
  if (look == looks_.end() || look->second.width_weight() < kLookMinS) return false;
  *fit = signature_.Compare(look->second, kLookMinS, kLookGaitMinS, width_only);
  return fit->distance <= cfg_.signature_tolerance();
}

bool TargetLock::GaitSeen(const tracking::TrackedPerson& p) const {
  const auto look = looks_.find(p.id);
  return look != looks_.end() && look->second.speed_weight() >= kLookGaitMinS;
}

bool TargetLock::LookMismatch(absl::Time t, const tracking::TrackedPerson& same,
                              const std::vector<tracking::TrackedPerson>& people,
                              SignatureFit* fit) {
  if (!cfg_.use_signature()) return false;
  const double dt = std::clamp(absl::ToDoubleSeconds(t - last_seen_), 0.0, 1.0);
  if (SignatureReady() && !LooksLikeTarget(same, /*width_only=*/true, fit) && !fit->cue.empty()) {
    if (!mismatch_since_) mismatch_since_ = t;
    return absl::ToDoubleSeconds(t - *mismatch_since_) >= cfg_.signature_mismatch_s();
  }
  mismatch_since_.reset();
  bool alone = same.updated;
  for (const auto& p : people) {
    if (p.id != same.id && Confirmed(p) && std::hypot(p.x - same.x, p.y - same.y) < kSureAloneM)
      alone = false;
  }
  if (alone) signature_.Learn(same, dt);
  return false;
}

void TargetLock::Update(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
                        std::vector<LockEvent>* events) {
  WatchLooks(t, people);
  if (status_.state == LockState::kUnlocked || status_.state == LockState::kLost) return;
  const tracking::TrackedPerson* same = nullptr;
  for (const auto& p : people) {
    if (p.id == status_.track_id) same = &p;
  }
  if (status_.state == LockState::kLocked) {
    if (same != nullptr && !Confirmed(*same)) {
      // The tracker only predicts it: following a prediction for long is
      // following nobody.
      Enter(LockState::kOccluded, t);
      events->push_back(
          {LockEvent::Kind::kOccluded, status_.track_id, 0, "target not seen (track coasting)"});
      return;
    }
    if (same != nullptr) {
      const double dt = std::max(absl::ToDoubleSeconds(t - last_seen_), kMinRateSpanS);
      const double lp = std::hypot(same->x - status_.x, same->y - status_.y);
      const double bearing = std::atan2(same->sensor_y, same->sensor_x);
      const double rate = std::abs(std::remainder(bearing - status_.bearing_rad, 2 * M_PI)) / dt;
      status_.displacement_m = lp;
      status_.bearing_rate_radps = rate;
      SignatureFit fit;
      if (lp < cfg_.displacement_gate_m() && rate < cfg_.bearing_rate_gate_radps() &&
          LookMismatch(t, *same, people, &fit)) {
        // The track kept moving smoothly but is not the target any more: it
        // took someone else's legs, a coat, a post. The target is predicted
        // from where it was while it still looked itself.
        mismatch_since_.reset();
        let_go_[same->id] = t;
        status_.x = status_.predicted_x = fitted_.x;
        status_.y = status_.predicted_y = fitted_.y;
        status_.vx = fitted_.vx;
        status_.vy = fitted_.vy;
        last_seen_ = fitted_.seen;
        Enter(LockState::kOccluded, t);
        LockEvent e{LockEvent::Kind::kOccluded, status_.track_id, 0,
                    absl::StrFormat("track no longer looks like the target (%s)", fit.Describe())};
        e.signature_distance = fit.distance;
        events->push_back(e);
        return;
      }
      if (lp < cfg_.displacement_gate_m() && rate < cfg_.bearing_rate_gate_radps()) {
        Take(*same, t);
        // While the track may be sliding onto someone else, the target's own
        // legs may start a new track beside it: not someone else yet.
        if (mismatch_since_) return;
        for (const auto& p : people) {
          if (p.id == same->id) continue;
          const bool beside = std::hypot(p.x - same->x, p.y - same->y) < kBesideTargetM;
          others_.try_emplace(p.id, Other{t, beside}).first->second.last_seen = t;
        }
        return;
      }
      // The track jumped: most likely it swapped onto someone else.
      Enter(LockState::kOccluded, t);
      events->push_back({LockEvent::Kind::kOccluded, status_.track_id, 0,
                         lp >= cfg_.displacement_gate_m()
                             ? absl::StrFormat("displacement %.2f m broke the %.2f m gate", lp,
                                               cfg_.displacement_gate_m())
                             : absl::StrFormat("bearing rate %.2f rad/s broke the %.2f rad/s gate",
                                               rate, cfg_.bearing_rate_gate_radps())});
      return;
    }
    Enter(LockState::kOccluded, t);
    events->push_back({LockEvent::Kind::kOccluded, status_.track_id, 0, "target not seen"});
    return;
  }
  if (status_.state == LockState::kSearching) {
    // Turned towards where it was last expected, the lock takes only a
    // track that looks like the target, anywhere within the search radius,
    // and judged on its gait too.
    if (Reacquire(t, people, cfg_.search_radius_m(), events)) return;
    if (absl::ToDoubleSeconds(t - status_.since) >= cfg_.search_timeout_s()) {
      Enter(LockState::kLost, t);
      events->push_back({LockEvent::Kind::kLost, status_.track_id, 0,
                         absl::StrFormat("not found in a %.1f s search", cfg_.search_timeout_s())});
    }
    return;
  }
  // OCCLUDED: look for the target where it should be by now.
  // At constant velocity, bounded: a tracker's velocity spike or a long
  // occlusion must not put the goal metres from anyone.
  const double since_seen = std::clamp(absl::ToDoubleSeconds(t - last_seen_), 0.0, kMaxPredictionS);
  const double speed = std::hypot(status_.vx, status_.vy);
  const double k = speed > kMaxPredictedMps ? kMaxPredictedMps / speed : 1.0;
  status_.predicted_x = status_.x + k * status_.vx * since_seen;
  status_.predicted_y = status_.y + k * status_.vy * since_seen;
  const double occluded_for = absl::ToDoubleSeconds(t - status_.since);
  const double radius =
      std::min(cfg_.reacquire_radius_m() + cfg_.reacquire_growth_mps() * occluded_for,
               std::max(cfg_.reacquire_max_radius_m(), cfg_.reacquire_radius_m()));
  if (Reacquire(t, people, radius, events)) return;
  if (occluded_for >= cfg_.occluded_timeout_s()) {
    const std::string why = absl::StrFormat("occluded for %.1f s", cfg_.occluded_timeout_s());
    if (cfg_.search_timeout_s() > 0 && SignatureReady()) {
      // The prediction stops here: the search looks where it pointed.
      Enter(LockState::kSearching, t);
      events->push_back(
          {LockEvent::Kind::kSearching, status_.track_id, 0,
           absl::StrFormat("%s; searching for %.1f s", why, cfg_.search_timeout_s())});
    } else {
      Enter(LockState::kLost, t);
      events->push_back({LockEvent::Kind::kLost, status_.track_id, 0, why});
    }
  }
}

bool TargetLock::Reacquire(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
                           double radius_m, std::vector<LockEvent>* events) {
  for (auto it = others_.begin(); it != others_.end();) {
    // Counted from the target's last sighting: while it is unseen nobody is
    // seen beside it, and a search 5-15 s later must still know them.
    it = last_seen_ - it->second.last_seen > kOthersMemory ? others_.erase(it) : std::next(it);
  }
  for (auto it = let_go_.begin(); it != let_go_.end();) {
    it = t - it->second > kOthersMemory ? let_go_.erase(it) : std::next(it);
  }
  const tracking::TrackedPerson* best = nullptr;
  SignatureFit best_fit;
  double best_d = radius_m;
  for (const auto& p : people) {
    const double d = std::hypot(p.x - status_.predicted_x, p.y - status_.predicted_y);
    const auto other = others_.find(p.id);
    SignatureFit fit;
    const bool let_go = let_go_.count(p.id) > 0;
    if (Confirmed(p) && d <= best_d &&
        (other == others_.end() || other->second.first_seen_beside) &&
        LooksLikeTarget(p, /*width_only=*/false, &fit) &&
        (status_.state != LockState::kSearching || GaitSeen(p)) &&
        (!let_go || fit.distance <= kLetGoFit * cfg_.signature_tolerance())) {
      best = &p;
      best_d = d;
      best_fit = fit;
    }
  }
  if (best == nullptr) return false;
  const uint64_t before = status_.track_id;
  const char* where = status_.state == LockState::kSearching ? "searching, " : "";
  Take(*best, t);
  status_.bearing_rate_radps = status_.displacement_m = 0;
  Enter(LockState::kLocked, t);
  const std::string look =
      best_fit.cue.empty()
          ? std::string()
          : absl::StrFormat(", look %.2f of the tolerance (%s)", best_fit.distance, best_fit.cue);
  LockEvent e = best->id == before
                    ? LockEvent{LockEvent::Kind::kLocked, best->id, 0,
                                absl::StrFormat("%sseen again %.2f m from the predicted position%s",
                                                where, best_d, look)}
                    : LockEvent{LockEvent::Kind::kReacquired, best->id, before,
                                absl::StrFormat("%s%.2f m from the predicted position%s", where,
                                                best_d, look)};
  e.prediction_distance_m = best_d;
  if (!best_fit.cue.empty()) e.signature_distance = best_fit.distance;
  events->push_back(e);
  return true;
}

}  // namespace legd::following
