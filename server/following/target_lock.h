#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "legd/v1/following.pb.h"
#include "server/following/target_signature.h"
#include "server/tracking/people_tracker.h"

namespace legd::following {

// In this order for legd_lock_state's values (SEARCHING came last).
enum class LockState { kUnlocked, kLocked, kOccluded, kLost, kSearching };
const char* LockStateName(LockState s);

// Something the lock did that a client must hear about: the target never
// changes silently.
struct LockEvent {
  enum class Kind { kLocked, kReacquired, kOccluded, kLost, kReleased, kSearching };
  Kind kind;
  uint64_t track_id = 0;           // the (new) target track
  uint64_t previous_track_id = 0;  // kReacquired: the track it was before
  std::string reason;
  // The evidence for an identity decision (kLocked on a track seen again,
  // kReacquired, kOccluded on a signature mismatch); negative when it was
  // not judged: the track's distance from the predicted position, and how
  // far its look was from the target's signature (1 = at the tolerance).
  double prediction_distance_m = -1;
  double signature_distance = -1;
};
const char* LockEventName(LockEvent::Kind k);

struct LockStatus {
  LockState state = LockState::kUnlocked;
  uint64_t track_id = 0;
  // Last seen target (its position and velocity when last LOCKED on it),
  // fixed frame.
  double x = 0, y = 0, vx = 0, vy = 0;
  // OCCLUDED: where it should be by now, at constant velocity from there
  // (at most 3 s and 2 m/s of it; fixed frame); SEARCHING: that place,
  // frozen when the search began. What the robot drives or turns towards
  // while it cannot see the target.
  double predicted_x = 0, predicted_y = 0;
  // In the latest scan's sensor frame; valid while LOCKED.
  double range_m = 0, bearing_rad = 0, sensor_x = 0, sensor_y = 0;
  // Gate values of the latest update (the paper's Δθ/Δt and L_p).
  double bearing_rate_radps = 0, displacement_m = 0;
  absl::Time since;  // when the state was entered
};

// Locks onto one tracked person and keeps the lock while the paper's gates
// hold (§2.3: bearing rate below δc, displacement per interval below δf).
// A vanished target or a broken gate makes the lock OCCLUDED; it is
// re-acquired by a confirmed track near the predicted position - never by a
// track that was seen beside the target in the last 10 s, which is someone
// else, nor by one that does not look like the target (TargetSignature) -
// reported as an explicit event. After occluded_timeout_s it SEARCHes for
// search_timeout_s, taking back only a track that looks like the target,
// then is LOST. Pure: time comes with each update.
class TargetLock {
 public:
  explicit TargetLock(const v1::TargetLockConfig& config) : cfg_(config) {}
  // New gates and timeouts from the next update on; the lock, its target
  // and the signature learnt so far stay.
  void set_config(const v1::TargetLockConfig& config) { cfg_ = config; }

  // NOT_FOUND when the track is not a confirmed person of `people`.
  absl::Status Lock(uint64_t track_id, const std::vector<tracking::TrackedPerson>& people,
                    absl::Time t, std::vector<LockEvent>* events);
  // The nearest confirmed person within max_lock_range_m; NOT_FOUND if none.
  absl::Status LockNearest(const std::vector<tracking::TrackedPerson>& people, absl::Time t,
                           std::vector<LockEvent>* events);
  void Release(absl::Time t, std::vector<LockEvent>* events);

  // One scan's people (fixed frame positions, sensor-frame positions).
  void Update(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
              std::vector<LockEvent>* events);

  const LockStatus& status() const { return status_; }
  const TargetSignature& signature() const { return signature_; }

 private:
  void Take(const tracking::TrackedPerson& p, absl::Time t);
  void Enter(LockState s, absl::Time t);
  // Every reported track's recent look (PersonLook), for the signature.
  void WatchLooks(absl::Time t, const std::vector<tracking::TrackedPerson>& people);
  // LOCKED on `same` this scan, gates passed: learns the signature while
  // sure; true when its look has been off the signature signature_mismatch_s
  // long (then `fit` says how).
  bool LookMismatch(absl::Time t, const tracking::TrackedPerson& same,
                    const std::vector<tracking::TrackedPerson>& people, SignatureFit* fit);
  // May `p` be the target by its look (`width_only`: by its leg width)?
  // Fills `fit` when judged.
  bool LooksLikeTarget(const tracking::TrackedPerson& p, bool width_only, SignatureFit* fit) const;
  bool SignatureReady() const;
  // A second or more of `p` walking seen (its gait cues can be compared).
  bool GaitSeen(const tracking::TrackedPerson& p) const;
  // The confirmed track nearest the prediction within `radius_m` that may be
  // the target (not someone else seen beside it, its look fits): LOCKED on
  // it with an event carrying the evidence. False if there is none.
  bool Reacquire(absl::Time t, const std::vector<tracking::TrackedPerson>& people, double radius_m,
                 std::vector<LockEvent>* events);

  v1::TargetLockConfig cfg_;
  LockStatus status_;
  absl::Time last_seen_;
  // Tracks seen at the same time as the target while it was LOCKED: other
  // people, who never re-acquire it — unless first seen beside it.
  struct Other {
    absl::Time last_seen;
    bool first_seen_beside = false;
  };
  std::map<uint64_t, Other> others_;
  TargetSignature signature_;
  std::map<uint64_t, PersonLook> looks_;
  absl::Time last_update_ = absl::InfinitePast();
  std::optional<absl::Time> mismatch_since_;
  // Tracks let go of for their look, when: taken back only on a clear fit
  // (a coat's look hovers about the edge).
  std::map<uint64_t, absl::Time> let_go_;
  // The target as last taken while its look fitted: where a track that
  // slid onto something else left it, to predict from.
  struct Fitted {
    double x = 0, y = 0, vx = 0, vy = 0;
    absl::Time seen;
  };
  Fitted fitted_;
};

}  // namespace legd::following
