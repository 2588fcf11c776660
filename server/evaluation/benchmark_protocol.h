#pragma once

#include <optional>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "server/evaluation/clear_mot.h"

namespace legd::evaluation {

// Who in a dataset is annotated.
enum class Annotated {
  kAll,     // every visible person: a tracked person nobody annotated is a false positive
  kTarget,  // only the followed person: false positives are not errors
};

// How an annotated dataset is scored, the same in legd-eval and in the
// daemon's online counters.
struct BenchmarkProtocol {
  std::string name;
  MotConventions conventions;
  Annotated annotated = Annotated::kAll;
  // As given or known, in degrees (conventions.bearing_window_rad is it
  // in radians).
  std::optional<std::pair<double, double>> bearing_window_deg;
  // Where the annotation and window came from, for the report:
  // "--annotated, --bearing_window_deg", "leg_tracker_benchmarks defaults
  // for general_tracking_moving_1", "simulation: everyone annotated".
  std::string chosen_by;
  bool ignore_false_positives() const { return annotated == Annotated::kTarget; }
};

// What the user said about a dataset's scoring; unset: not said.
struct ScoringChoice {
  std::optional<Annotated> annotated;
  std::optional<std::pair<double, double>> bearing_window_deg;  // [lo, hi], degrees, lo < hi
};

// "all" | "target".
absl::StatusOr<Annotated> ParseAnnotated(const std::string& text);
// "LO,HI" in degrees within [-180, 180], LO < HI.
absl::StatusOr<std::pair<double, double>> ParseBearingWindowDeg(const std::string& text);

// The protocol `name` ("leigh2015": T = 0.75 m, d < T, any earlier match
// kept, transfers are switches; "pymotmetrics": the same threshold with
// py-motmetrics' rules) for the dataset at `dataset_path`. Who is annotated
// and the bearing window come from `choice` where given; otherwise from
// the dataset when it is known: the leg_tracker_benchmarks bags by file
// name (general_tracking_moving_1: everyone, inside bearing [-80, 12] deg;
// person_following_outdoor_1: the target only) and simulated datasets
// (sim://: everyone, the whole scan). A dataset that is neither, with no
// choice of who is annotated, is refused with INVALID_ARGUMENT when
// `refuse_unknown` (legd-eval), or scored as annotated throughout (the
// daemon's counters, which count only where ground truth comes).
absl::StatusOr<BenchmarkProtocol> ResolveProtocol(const std::string& dataset_path,
                                                  const std::string& name,
                                                  const ScoringChoice& choice, bool refuse_unknown);

}  // namespace legd::evaluation
