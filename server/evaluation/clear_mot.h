#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "base/scan_frame.h"

namespace legd::evaluation {

// How a CLEAR MOT implementation decides what is a match and a switch. The
// published evaluators differ exactly here (leg-detection.md §4.2).
struct MotConventions {
  double threshold = 0.75;  // T: pairs farther apart are not pairable
  bool inclusive = true;    // true: d <= T pairs (py-motmetrics, MOTscore); false: d < T (Leigh)
  // Which earlier correspondence is kept before the new assignment: only one
  // made in the previous update (py-motmetrics), or the latest one from any
  // earlier frame (Bernardin's MOTscore, Leigh's clear_mot.py).
  enum class Keep { kLastFrame, kAnyEarlierFrame } keep = Keep::kLastFrame;
  // Whether a hypothesis taken over from another object (TRANSFER) counts as
  // an ID switch (MOTscore, Leigh) or not (py-motmetrics).
  bool transfer_is_switch = false;
  // When set, ground truth and hypotheses outside [min, max] bearing
  // (atan2(y, x), radians) are dropped before scoring (Leigh's sector).
  std::optional<std::pair<double, double>> bearing_window_rad;

  static MotConventions PyMotMetrics(double threshold);
  // Bernardin & Stiefelhagen's MOTscore.pl (CLEAR 2007).
  static MotConventions Bernardin2007(double threshold);
  // Leigh et al. ICRA 2015 clear_mot.py: T = 0.75 m, d < T, any earlier
  // match kept, transfers are switches.
  static MotConventions Leigh2015();
};

// An object as CLEAR MOT scores it: a ground-truth person or a hypothesis.
using MotObject = PersonPosition;

enum class MotEventType { kMatch, kSwitch, kTransfer, kAscend, kMigrate, kMiss, kFalsePositive };

struct MotEvent {
  int64_t frame = 0;
  MotEventType type = MotEventType::kMatch;
  std::optional<int64_t> oid;
  std::optional<int64_t> hid;
  double distance = 0;  // NaN for misses and false positives
};

struct MotSummary {
  int64_t frames = 0;
  int64_t ground_truth = 0;  // num_objects
  int64_t predictions = 0;   // hypotheses seen
  int64_t matches = 0;       // correspondences that are not switches
  int64_t switches = 0;      // counted in MOTA
  int64_t transfers = 0;     // hypothesis taken from another object (py-motmetrics TRANSFER)
  int64_t ascends = 0;
  int64_t migrates = 0;
  int64_t misses = 0;
  int64_t false_positives = 0;
  int64_t fragmentations = 0;
  double distance_sum = 0;  // over matches + switches, in the distance unit

  int64_t detections() const { return matches + switches; }
  // 1 - (misses + false positives + switches) / ground truth; -inf with no
  // ground truth but false positives, NaN with neither.
  double mota() const;
  // Mean distance of the correspondences; NaN without any.
  double motp() const;
};

// Accumulates CLEAR MOT over frames, one Update* per frame in order
// (including empty frames). Pure; no I/O.
class ClearMotAccumulator {
 public:
  // What is kept besides the running counts.
  enum class Records {
    kAll,         // every event and each object's per-frame history: events(), fragmentations
    kCountsOnly,  // constant memory per object and hypothesis id, for a daemon that runs for days
  };
  explicit ClearMotAccumulator(const MotConventions& conventions, Records records = Records::kAll);

  // Positions in one frame; distance is plain Euclidean, pairs beyond the
  // threshold are not pairable, and the bearing window is applied.
  void UpdatePositions(int64_t frame, const std::vector<MotObject>& ground_truth,
                       const std::vector<MotObject>& hypotheses);

  // A precomputed distance matrix (row = object, column = hypothesis);
  // NaN means not pairable. The threshold applies to finite entries too.
  void UpdateDistances(int64_t frame, const std::vector<int64_t>& oids,
                       const std::vector<int64_t>& hids, const Eigen::MatrixXd& distances);

  // With Records::kCountsOnly, fragmentations stay 0.
  MotSummary Summary() const;
  // The running counts without the fragmentation pass (cheap; per frame).
  const MotSummary& running() const { return sum_; }
  // Empty with Records::kCountsOnly.
  const std::vector<MotEvent>& events() const { return events_; }

 private:
  bool Pairable(double d) const;

  MotConventions conv_;
  const bool keep_records_;
  int64_t frames_ = 0;
  int64_t last_frame_ = 0;
  bool have_last_frame_ = false;
  std::map<int64_t, int64_t> obj_to_hyp_;     // latest partner of each object (py: m)
  std::map<int64_t, int64_t> hyp_to_obj_;     // latest partner of each hypothesis (py: res_m)
  std::map<int64_t, int64_t> last_match_;     // frame of the object's latest correspondence
  std::map<int64_t, bool> hyp_seen_matched_;  // hypothesis ever matched (py: hypHistory)
  // Per object, tracked (true) or missed (false) in each frame it appeared, for fragmentations.
  std::map<int64_t, std::vector<bool>> tracked_history_;
  MotSummary sum_;
  std::vector<MotEvent> events_;
};

const char* MotEventTypeName(MotEventType type);

}  // namespace legd::evaluation
