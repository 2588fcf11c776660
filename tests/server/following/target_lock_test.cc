// The lock's states and events: gates, re-acquisition, never onto a known
// other person, timeouts.

#include "server/following/target_lock.h"

#include "gtest/gtest.h"
#include "proto/config_rules.h"

namespace legd::following {
namespace {

using tracking::PersonState;
using tracking::TrackedPerson;

TrackedPerson P(uint64_t id, double x, double y, PersonState st = PersonState::kConfirmed) {
  TrackedPerson p;
  p.id = id;
  p.state = st;
  p.x = p.sensor_x = x;
  p.y = p.sensor_y = y;
  return p;
}
absl::Time T(double s) { return absl::UnixEpoch() + absl::Seconds(s); }

v1::TargetLockConfig Defaults() {
  v1::TargetLockConfig c;
  MaterializeDefaults(&c);
  return c;
}

TEST(TargetLockTest, LocksByIdOrNearestAndFollowsSmoothMotion) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  EXPECT_EQ(lock.Lock(9, {P(1, 2, 0)}, T(0), &ev).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(lock.Lock(1, {P(1, 2, 0, PersonState::kTentative)}, T(0), &ev).code(),
            absl::StatusCode::kNotFound);
  ASSERT_TRUE(lock.LockNearest({P(1, 3, 0), P(2, 1.5, 0.5), P(3, 9, 0)}, T(0), &ev).ok());
  EXPECT_EQ(lock.status().track_id, 2u);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kLocked);
  ev.clear();
  for (int i = 1; i <= 20; ++i)
    lock.Update(T(i * 0.05), {P(1, 3, 0), P(2, 1.5 + 0.05 * i, 0.5)}, &ev);
  EXPECT_TRUE(ev.empty());
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  EXPECT_NEAR(lock.status().x, 2.5, 1e-9);
  EXPECT_NEAR(lock.status().displacement_m, 0.05, 1e-9);
}

TEST(TargetLockTest, AJumpBreaksTheGateAndAKnownOtherNeverReacquires) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {P(1, 2, 0), P(2, 2, 1.0)}, T(0), &ev).ok());
  lock.Update(T(0.05), {P(1, 2, 0), P(2, 2, 1.0)}, &ev);
  ev.clear();
  // Track 1 jumps 1 m (it swapped onto someone): not followed.
  lock.Update(T(0.1), {P(1, 2, 1.0), P(2, 2, 1.0)}, &ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kOccluded);
  EXPECT_NE(ev[0].reason.find("displacement"), std::string::npos);
  ev.clear();
  // Track 2 (seen beside the target) walks onto the predicted position: no.
  lock.Update(T(0.15), {P(2, 2, 0.05)}, &ev);
  EXPECT_TRUE(ev.empty());
  EXPECT_EQ(lock.status().state, LockState::kOccluded);
  // A new track there is the target again, announced as such.
  lock.Update(T(0.2), {P(2, 2, 0.05), P(7, 2.1, -0.1)}, &ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kReacquired);
  EXPECT_EQ(ev[0].track_id, 7u);
  EXPECT_EQ(ev[0].previous_track_id, 1u);
  EXPECT_EQ(lock.status().state, LockState::kLocked);
}

TEST(TargetLockTest, AFastBearingChangeBreaksTheGate) {
  auto cfg = Defaults();
  cfg.set_bearing_rate_gate_radps(2.0);
  cfg.set_displacement_gate_m(5.0);
  TargetLock lock(cfg);
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {P(1, 1, 0)}, T(0), &ev).ok());
  ev.clear();
  lock.Update(T(0.05), {P(1, 1, 0.2)}, &ev);  // 0.197 rad in 0.05 s = 3.9 rad/s
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NE(ev[0].reason.find("bearing rate"), std::string::npos);
}

// Two LiDARs' frames a millisecond apart see the target from two
// viewpoints: the few millimetres its track moves between them are no jump.
TEST(TargetLockTest, FramesAMillisecondApartDoNotBreakTheBearingGate) {
  TargetLock lock(Defaults());  // 6 rad/s
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {P(1, 1.5, 0)}, T(0), &ev).ok());
  ev.clear();
  for (int i = 2; i <= 40; ++i) {
    // The front LiDAR's frame every 25 ms, the back one's 1 ms after it,
    // 12 mm across the line of sight (8 mrad: 8 rad/s over 1 ms).
    lock.Update(T((i / 2) * 0.025 + (i % 2) * 0.001), {P(1, 1.5, (i % 2) * 0.012)}, &ev);
  }
  EXPECT_TRUE(ev.empty()) << ev[0].reason;
  EXPECT_EQ(lock.status().state, LockState::kLocked);
}

TEST(TargetLockTest, OccludedTooLongIsLostAndStaysLost) {
  auto cfg = Defaults();
  cfg.set_search_timeout_s(0);  // no search: LOST at the occlusion's timeout
  TargetLock lock(cfg);
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {P(1, 2, 0)}, T(0), &ev).ok());
  lock.Update(T(0.05), {}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kOccluded);
  lock.Update(T(4.9), {}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kOccluded) << "occlusions of 5 s are waited out";
  lock.Update(T(5.1), {}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kLost);
  EXPECT_EQ(ev.back().kind, LockEvent::Kind::kLost);
  ev.clear();
  lock.Update(T(5.2), {P(1, 2, 0), P(5, 2, 0)}, &ev);  // even the same id does not re-lock
  EXPECT_EQ(lock.status().state, LockState::kLost);
  EXPECT_TRUE(ev.empty());
  lock.Release(T(5.3), &ev);
  EXPECT_EQ(lock.status().state, LockState::kUnlocked);
  EXPECT_EQ(ev.back().kind, LockEvent::Kind::kReleased);
}

TEST(TargetLockTest, ATrackFirstSeenRightBesideTheTargetMayReacquireIt) {
  // The tracker left the target's person (1) on a post the target passed
  // while its walking legs started person 9, first seen 0.5 m from it;
  // then person 1 goes. 9 is the target again, announced as such.
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {P(1, 2, 0)}, T(0), &ev).ok());
  lock.Update(T(0.05), {P(1, 2, 0), P(9, 2, 0.5)}, &ev);
  lock.Update(T(0.1), {P(1, 2, 0), P(9, 2, 0.55)}, &ev);
  ev.clear();
  lock.Update(T(0.15), {P(9, 2, 0.58)}, &ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kOccluded);
  ev.clear();
  lock.Update(T(0.2), {P(9, 2, 0.6)}, &ev);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kReacquired);
  EXPECT_EQ(ev[0].track_id, 9u);
  EXPECT_EQ(ev[0].previous_track_id, 1u);
  EXPECT_EQ(lock.status().state, LockState::kLocked);
}

TEST(TargetLockTest, TheReacquireRadiusGrowsWhileOccluded) {
  TargetLock lock(Defaults());  // 0.6 m + 0.5 m/s, at most 1.5 m
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {P(1, 2, 0)}, T(0), &ev).ok());
  lock.Update(T(0.05), {}, &ev);
  lock.Update(T(0.1), {P(4, 3.0, 0)}, &ev);  // 1 m away after 0.05 s: too far
  EXPECT_EQ(lock.status().state, LockState::kOccluded);
  lock.Update(T(1.05), {P(4, 3.0, 0)}, &ev);  // after 1 s: radius 1.1 m
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  EXPECT_EQ(lock.status().track_id, 4u);
}

}  // namespace
}  // namespace legd::following

namespace legd::following {
namespace {

TEST(TargetLockCoastingTest, ACoastingTrackIsOccludedAndRelocksWithoutAnIdentityChange) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(4, {P(4, 2, 0)}, T(0), &ev).ok());
  lock.Update(T(0.05), {P(4, 2.05, 0)}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  // The tracker only predicts the track: the robot must not follow that.
  ev.clear();
  lock.Update(T(0.10), {P(4, 2.10, 0, PersonState::kOccluded)}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kOccluded);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kOccluded);
  // Seen again near the prediction: LOCKED on the same id, not a reacquisition.
  ev.clear();
  lock.Update(T(0.15), {P(4, 2.15, 0)}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  EXPECT_EQ(lock.status().track_id, 4u);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kLocked);
}

}  // namespace
}  // namespace legd::following

// Who the target is: a track that slides onto a coat is let go of, and only
// a track that looks like the target gets the lock back.
namespace legd::following {
namespace {

// Person `id` at (x, y) walking along x at 0.8 m/s, its legs this scan
// `width` wide (0.11: a leg; 0.55: a long coat).
TrackedPerson Walking(uint64_t id, double x, double y, double width) {
  TrackedPerson p = P(id, x, y);
  p.vx = 0.8;
  p.updated = true;
  p.legs_seen = 2;
  p.leg_width_m = width;
  p.leg_spacing_m = 0.35;
  return p;
}

TEST(TargetLockSignatureTest, ATrackThatTakesOverACoatLetsGoAndOnlyTheTargetsLookReacquires) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {Walking(1, 1, 0, 0.11)}, T(0), &ev).ok());
  int i = 1;
  for (; i <= 60; ++i) lock.Update(T(0.05 * i), {Walking(1, 1 + 0.04 * i, 0, 0.11)}, &ev);
  ASSERT_TRUE(lock.signature().Ready(Defaults().signature_learn_s()));
  ev.clear();
  // The track takes a coat's one wide cluster, moving on smoothly (every
  // gate passes): within half a second the lock lets go, naming the cue.
  int occluded_at = -1;
  for (int k = 0; k < 20 && occluded_at < 0; ++k, ++i) {
    lock.Update(T(0.05 * i), {Walking(1, 1 + 0.04 * i, 0, 0.55)}, &ev);
    if (lock.status().state == LockState::kOccluded) occluded_at = k;
  }
  ASSERT_GE(occluded_at, 0);
  EXPECT_LE(occluded_at, 14) << "well within a second";
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kOccluded);
  EXPECT_NE(ev[0].reason.find("width"), std::string::npos) << ev[0].reason;
  EXPECT_GT(ev[0].signature_distance, 1.0);
  ev.clear();
  // The coat's track, right on the prediction, does not get it back; a new
  // track with the target's legs beside it does, with its evidence.
  for (int k = 0; k < 10; ++k, ++i) {
    lock.Update(T(0.05 * i),
                {Walking(1, 1 + 0.04 * i, 0, 0.55), Walking(7, 1.3 + 0.04 * i, 0.3, 0.11)}, &ev);
  }
  EXPECT_EQ(lock.status().track_id, 7u);
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kReacquired);
  EXPECT_EQ(ev[0].previous_track_id, 1u);
  EXPECT_GE(ev[0].prediction_distance_m, 0.0);
  EXPECT_GE(ev[0].signature_distance, 0.0);
  EXPECT_LE(ev[0].signature_distance, 1.0);
}

TEST(TargetLockSignatureTest, WithoutTheSignatureTheSlidingTrackKeepsTheLock) {
  auto cfg = Defaults();
  cfg.set_use_signature(false);
  TargetLock lock(cfg);
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {Walking(1, 1, 0, 0.11)}, T(0), &ev).ok());
  for (int i = 1; i <= 100; ++i) {
    lock.Update(T(0.05 * i), {Walking(1, 1 + 0.04 * i, 0, i > 60 ? 0.55 : 0.11)}, &ev);
  }
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  EXPECT_EQ(ev.size(), 1u) << "only the lock itself";
}

TEST(TargetLockSignatureTest, ItLearnsOnlyWhileNobodyElseIsNear) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {Walking(1, 1, 0, 0.11)}, T(0), &ev).ok());
  // Someone walks 0.5 m beside the target the whole time: nothing learnt,
  // so nothing judged.
  for (int i = 1; i <= 100; ++i) {
    lock.Update(T(0.05 * i),
                {Walking(1, 1 + 0.04 * i, 0, 0.11), Walking(2, 1 + 0.04 * i, 0.5, 0.11)}, &ev);
  }
  EXPECT_FALSE(lock.signature().Ready(Defaults().signature_learn_s()));
  EXPECT_EQ(lock.signature().learned().width_weight(), 0.0);
}

}  // namespace
}  // namespace legd::following

namespace legd::following {
namespace {

// Locked on a walker long enough to learn its look, then it vanishes.
void LockLearnAndLose(TargetLock* lock, std::vector<LockEvent>* ev) {
  ASSERT_TRUE(lock->Lock(1, {Walking(1, 1, 0, 0.11)}, T(0), ev).ok());
  for (int i = 1; i <= 60; ++i) lock->Update(T(0.05 * i), {Walking(1, 1 + 0.04 * i, 0, 0.11)}, ev);
  ASSERT_TRUE(lock->signature().Ready(Defaults().signature_learn_s()));
  lock->Update(T(3.05), {}, ev);
  ASSERT_EQ(lock->status().state, LockState::kOccluded);
}

TEST(TargetLockSearchTest, AfterTheOcclusionItSearchesThenIsLost) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  LockLearnAndLose(&lock, &ev);
  ev.clear();
  lock.Update(T(3.05 + 5.0), {}, &ev);
  ASSERT_EQ(lock.status().state, LockState::kSearching);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, LockEvent::Kind::kSearching);
  // Predicted at 3.4 m + 0.8 m/s x 3 s (the longest it extrapolates) =
  // 5.8 m on y = 0. Wearing a coat near there, or beyond the search radius
  // (3 m): not the target.
  lock.Update(T(8.2), {Walking(5, 6.5, 1.0, 0.55)}, &ev);
  for (int i = 0; i < 10; ++i)
    lock.Update(T(8.25 + 0.05 * i), {Walking(5, 6.5, 1.0, 0.55), Walking(6, 11.0, 0, 0.11)}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kSearching);
  // The target's look 2 m from where it was expected: taken back once a
  // second of its gait is seen (not before).
  for (int i = 0; i < 10; ++i) lock.Update(T(8.8 + 0.05 * i), {Walking(7, 5.5, 0.5, 0.11)}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kSearching) << "half a second of a look: width only";
  for (int i = 10; i < 30; ++i) lock.Update(T(8.8 + 0.05 * i), {Walking(7, 5.5, 0.5, 0.11)}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kLocked);
  EXPECT_EQ(lock.status().track_id, 7u);
  EXPECT_EQ(ev.back().kind, LockEvent::Kind::kReacquired);
  EXPECT_NE(ev.back().reason.find("searching"), std::string::npos) << ev.back().reason;
  EXPECT_NEAR(ev.back().prediction_distance_m, std::hypot(5.5 - 5.8, 0.5), 1e-6);
}

TEST(TargetLockSearchTest, NobodyFoundInTheSearchIsLost) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  LockLearnAndLose(&lock, &ev);
  lock.Update(T(8.1), {}, &ev);
  ASSERT_EQ(lock.status().state, LockState::kSearching);
  lock.Update(T(8.1 + 9.9), {}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kSearching);
  lock.Update(T(8.1 + 10.1), {}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kLost);
  EXPECT_EQ(ev.back().kind, LockEvent::Kind::kLost);
  EXPECT_NE(ev.back().reason.find("search"), std::string::npos);
}

TEST(TargetLockSearchTest, WithoutALearntSignatureThereIsNoSearch) {
  // Who the target is cannot be told: a search could take nobody back.
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  ASSERT_TRUE(lock.Lock(1, {Walking(1, 1, 0, 0.11)}, T(0), &ev).ok());
  lock.Update(T(0.05), {}, &ev);
  lock.Update(T(5.1), {}, &ev);
  EXPECT_EQ(lock.status().state, LockState::kLost);
}

TEST(TargetLockSearchTest, ThePredictionIsBoundedAndFrozenForTheSearch) {
  TargetLock lock(Defaults());
  std::vector<LockEvent> ev;
  LockLearnAndLose(&lock, &ev);
  // Seen last at 3.4 m walking at 0.8 m/s: at most 3 s of it, 5.8 m.
  lock.Update(T(7.0), {}, &ev);
  EXPECT_NEAR(lock.status().predicted_x, 3.4 + 0.8 * 3.0, 1e-6);
  lock.Update(T(8.1), {}, &ev);
  ASSERT_EQ(lock.status().state, LockState::kSearching);
  const double frozen = lock.status().predicted_x;
  lock.Update(T(12.0), {}, &ev);
  EXPECT_EQ(lock.status().predicted_x, frozen);
}

}  // namespace
}  // namespace legd::following
