// The whole loop in simulated time (tools/eval/closed_loop_run.h) with the
// shipped defaults: the robot follows each scenario's target.

#include <algorithm>
#include <iostream>
#include <vector>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "sim/scenario_loader.h"
#include "tools/eval/closed_loop_run.h"

namespace legd::eval {
namespace {

ClosedLoopResult RunScenario(const std::string& scenario, uint32_t seed,
                             bool ground_truth_people = false) {
  auto sc = sim::LoadScenario(scenario);
  EXPECT_TRUE(sc.ok()) << sc.status();
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  auto r = RunClosedLoop(*sc, seed, 60, config, 1.0, ground_truth_people);
  EXPECT_TRUE(r.ok()) << r.status();
  PrintClosedLoop(*r, scenario + " seed " + std::to_string(seed), std::cout);
  return *r;
}

ClosedLoopResult ExpectFollows(const std::string& scenario, uint32_t seed) {
  const ClosedLoopResult r = RunScenario(scenario, seed);
  EXPECT_TRUE(r.in_band_enough()) << "distance to the target within [L_s - 0.3, L_s + 0.7] m: "
                                  << r.in_band << " of " << r.judged << " scans";
  EXPECT_GT(r.locked, r.scans / 2);
  EXPECT_EQ(r.locked_on_target, r.locked) << "the lock never moved onto someone else";
  EXPECT_TRUE(r.clear_of_everyone()) << "closest " << r.closest_to_anyone_m << " m";
  return r;
}

TEST(ClosedLoopTest, FollowsTheTargetThroughTheCrossing) {
  const ClosedLoopResult r = ExpectFollows("crossing", 7);
  EXPECT_GE(r.between, 5) << "the interferer really came between robot and target";
}
// The lock and the controller apart from perception: given the true people,
// the robot steers around the room's posts and people and keeps its band
// (measured seeds 1-8: median 98.4 %, worst 93.9 % with the R2000's
// measured 8 mm range noise and the damper on the target's speed along
// the line of sight; 96.1 % and 88.3 % before those, with the model aiming
// round obstacles; 95.7 % and 92.3 % before that. With detours ranked by
// the straight-line distance the worst was 59.3 %: seed 8 waited in front
// of a post; without detours median 84 %, worst 57.9 %).
TEST(ClosedLoopTest, SteersThroughTheMessyRoomGivenTheTruePeople) {
  std::vector<double> bands;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    const ClosedLoopResult r = RunScenario("messy_indoor", seed, true);
    EXPECT_GE(r.closest_to_anyone_m, 0.5) << "seed " << seed;
    EXPECT_EQ(r.locked_on_target, r.locked) << "seed " << seed;
    EXPECT_LT(r.lost_at_scan, 0) << "seed " << seed;
    bands.push_back(r.in_band_fraction());
  }
  std::sort(bands.begin(), bands.end());
  EXPECT_GE(bands[bands.size() / 2], 0.9) << "median in band";
  EXPECT_GE(bands.front(), 0.85) << "worst in band";
}

// The whole loop with the tracker in the room, at the seed every closed-loop
// test uses (fixed long before it passed). It passes since the model aims
// round what stands between the robot and its place (93.0 % in band, 98.1 %
// since people are updated from their seen legs only, 97.5 % with 8 mm
// range noise and the line-of-sight damper; 81 % before, the robot
// standing 5 s behind a table leg with the lock right).
TEST(ClosedLoopTest, FollowsTheTargetThroughTheMessyRoom) { ExpectFollows("messy_indoor", 7); }

// Seed 37: a passer-by walks past the target the other way, 0.5-0.6 m
// apart; with the leg filters alone the target's person took the
// passer-by's legs and the lock went with it for 54 s. Each leg's cost now
// takes in its person's prediction (docs/tracking.md).
TEST(ClosedLoopTest, KeepsTheTargetWhenAPasserByWalksPastTheOtherWay) {
  ExpectFollows("messy_indoor", 37);
}

// One seed shows no more than that seed. Over the first ten seeds, as the
// issue's test counts a run (band, lock, clearance), at least 8 pass
// (measured: 10 of 10 since people let go of leg-like clutter, 9 before,
// 6 before each leg's cost took in its person; over seeds 1-180: 167,
// docs/following.md).
TEST(ClosedLoopTest, FollowsTheTargetThroughMostMessyRooms) {
  int passed = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed) passed += RunScenario("messy_indoor", seed).passed();
  EXPECT_GE(passed, 8);
}

}  // namespace
}  // namespace legd::eval
