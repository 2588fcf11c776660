#pragma once

#include <cstdint>
#include <ostream>
#include <vector>

#include "absl/status/statusor.h"
#include "legd/v1/config.pb.h"
#include "legd/v1/scenario.pb.h"
#include "server/following/target_lock.h"

namespace legd::eval {

// What one closed-loop run measures (the figures of docs/following.md).
struct ClosedLoopResult {
  int scans = 0;
  int judged = 0;            // scans after start-up (the robot, locked, first in the band)
  int in_band = 0;           // of those, distance to the target within [L_s - 0.3, L_s + 0.7] m
  int locked = 0;            // scans in state LOCKED
  int locked_on_target = 0;  // of those, the lock nearest to the scenario's target
  // The longest run of LOCKED scans with the lock nearest someone else: a
  // scan or two in a close pass versus a lock that went over to another.
  int longest_off_target_scans = 0;
  // The first LOCKED scan with the lock nearest someone else, and whom (the
  // simulated person's id); -1 and 0 if never.
  int first_off_target_scan = -1;
  uint32_t first_off_target_person = 0;
  int lost_at_scan = -1;             // the first scan in state LOST, -1 if never
  double closest_to_anyone_m = 1e9;  // while the robot drives (|v| > 0.05 m/s)
  int between = 0;                   // scans with someone else between the robot and the target
  // Stretches of scans in which fewer than kSeenBeams beams hit the target
  // (it stands behind someone or something, or out of range): the longest,
  // and how many lasted 1 s or more.
  double longest_hidden_s = 0;
  int hidden_over_1s = 0;
  std::vector<following::LockEvent> events;

  double in_band_fraction() const {
    return judged > 0 ? static_cast<double>(in_band) / judged : 0.0;
  }
  // The closed-loop test, criterion by criterion (docs/following.md).
  bool in_band_enough() const { return in_band * 10 >= judged * 9; }  // >= 90 %
  bool lock_kept() const { return locked_on_target == locked && locked > scans / 2; }
  bool clear_of_everyone() const { return closest_to_anyone_m >= 0.5; }
  bool passed() const { return in_band_enough() && lock_kept() && clear_of_everyone(); }
};

// The whole loop in simulated time: simulated scans → perception pipeline →
// target lock → following controller → wheel speeds → the simulated robot.
// After `lock_after_s` the confirmed track nearest to the scenario's target
// (within 0.5 m) is locked, as a user picking it would. Uses the config's
// perception (classifier and model), tracker and following sections;
// following is enabled. Deterministic for a scenario, seed and config.
// `ground_truth_people`: the lock sees the simulated people themselves
// instead of the tracker's (the scan still drives the stop zone), which
// measures the lock and controller apart from perception.
absl::StatusOr<ClosedLoopResult> RunClosedLoop(const v1::Scenario& scenario, uint32_t seed,
                                               double duration_s, const v1::DaemonConfig& config,
                                               double lock_after_s = 1.0,
                                               bool ground_truth_people = false);

// One line per run plus its lock events, for logs and legd-eval --follow.
void PrintClosedLoop(const ClosedLoopResult& r, const std::string& label, std::ostream& out);

}  // namespace legd::eval
