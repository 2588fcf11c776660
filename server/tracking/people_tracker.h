#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "absl/time/time.h"
#include "base/laser_scan.h"
#include "base/rigid2.h"
#include "legd/v1/tracking.pb.h"
#include "server/tracking/constant_velocity_kalman.h"
#include "server/tracking/occupancy_grid.h"

namespace legd::tracking {

// One classified cluster of this scan, in the sensor frame.
struct LegDetection {
  double x = 0;
  double y = 0;
  double score = 0;        // calibrated leg score in [0, 1]
  std::vector<int> beams;  // the scan beams of its points (for the map)
  double width_m = 0;      // first point to last (what the target's signature learns)
};

enum class PersonState { kTentative, kConfirmed, kOccluded };

struct TrackedPerson {
  uint64_t id = 0;
  PersonState state = PersonState::kTentative;
  double x = 0, y = 0;                // fixed frame, metres
  double vx = 0, vy = 0;              // fixed frame, m/s
  double sensor_x = 0, sensor_y = 0;  // in this scan's sensor frame
  double confidence = 0;              // [0, 1]
  int legs = 0;                       // leg tracks feeding it now (0-2)
  bool updated = false;               // its legs were seen in this scan (not coasting)
  // What its legs looked like in this scan (docs/following.md, who the
  // target is): how many of its legs got a cluster, their mean width, and
  // the distance between the two clusters when both did (0 otherwise).
  int legs_seen = 0;
  double leg_width_m = 0;
  double leg_spacing_m = 0;
};

// The multi-person tracker (docs/tracking.md): every cluster feeds a
// constant-velocity leg track (global nearest neighbour by Hungarian
// assignment on Mahalanobis distance with a gate); people are made of one or
// two leg tracks that show motion or stand where the local occupancy map saw
// free space, never where it is persistently occupied; tracks hidden behind
// nearer returns coast longer. Pure: time comes with each scan, no I/O.
class PeopleTracker {
 public:
  explicit PeopleTracker(const v1::TrackerConfig& config);
  // Daemon.UpdateConfig: new settings from the next scan on; the tracks
  // stay. The local map's own settings (map_*) are fixed at start.
  void set_config(const v1::TrackerConfig& config) { cfg_ = config; }
  ~PeopleTracker();

  // One scan. `pose` is the sensor in the fixed frame (from odometry); without
  // it the sensor frame is taken as fixed. Returns the people to report
  // (confirmed and occluded; tentative ones are kept internal).
  std::vector<TrackedPerson> Update(absl::Time time, const LaserScan& scan,
                                    const std::vector<LegDetection>& detections,
                                    const std::optional<Rigid2>& pose);

  size_t num_leg_tracks() const;
  size_t num_people() const;

 private:
  struct LegTrack;
  struct Person;
  // A leg track seen in two scans and min_leg_age_s old may start a person.
  bool OldEnough(const LegTrack& l, absl::Time time) const;
  // A person tracked confirm_s long is reported.
  bool Confirmed(const Person& p, absl::Time time) const;
  bool Occluded(double fx, double fy, const LaserScan& scan, const Rigid2& pose) const;
  // The local map's log-odds around a fixed-frame point (its cell and the
  // neighbours within half a cell).
  double MapLogOdds(double fx, double fy) const;

  // The steps of Update, in order (docs/tracking.md).
  // 1. Clusters to leg tracks (new tracks for the rest).
  void AssociateLegs(absl::Time time, const std::vector<LegDetection>& dets, const Rigid2& pose);
  // 2. Leg tracks unseen too long go.
  void DropLostLegs(absl::Time time, const LaserScan& scan, const Rigid2& pose);
  // 3. People keep, let go of and adopt legs.
  void AssignLegsToPeople(absl::Time time);
  // 4. People move with their legs; lost ones and duplicates go.
  void UpdatePeople(absl::Time time, const LaserScan& scan, const Rigid2& pose);
  // 5. New people from free leg tracks with evidence that they are people:
  // pairs that moved or stand in space seen free, standing pairs, single legs.
  void StartPeople(absl::Time time);
  void StartStandingPairs(absl::Time time);
  void StartPerson(const std::vector<LegTrack*>& legs, bool unproven, absl::Time time);
  // Someone's centre within person_leg_radius_m.
  bool NearPerson(double x, double y) const;
  struct LegPair;
  // Pairs of `legs` at most `max_d` apart, closest first.
  static std::vector<LegPair> ClosePairs(const std::vector<LegTrack*>& legs, double max_d);
  // 6. The occupancy map learns from the scan, except from people's legs.
  void LearnMap(const LaserScan& scan, const std::vector<LegDetection>& dets, const Rigid2& pose);
  // 7. The people to report.
  // What the person's legs looked like in this scan (TrackedPerson::legs_seen on).
  static void DescribeLegs(const Person& p, const std::vector<LegDetection>& dets,
                           TrackedPerson* t);
  std::vector<TrackedPerson> Report(absl::Time time, const Rigid2& pose,
                                    const std::vector<LegDetection>& dets) const;

  v1::TrackerConfig cfg_;
  std::optional<absl::Time> last_time_;
  std::vector<std::unique_ptr<LegTrack>> legs_;
  std::vector<std::unique_ptr<Person>> people_;
  uint64_t next_leg_id_ = 1;
  uint64_t next_person_id_ = 1;
  OccupancyGrid map_;
};

}  // namespace legd::tracking
