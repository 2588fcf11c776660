#pragma once

#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "legd/v1/perception.pb.h"
#include "legd/v1/tracking.pb.h"
#include "server/evaluation/clear_mot.h"
#include "server/perception/leg_classifier_interface.h"
#include "tools/eval/annotated_bag.h"

namespace legd::eval {

// How a dataset is scored.
struct EvalProtocol {
  std::string name;
  evaluation::MotConventions conventions;
  // Only the followed person is annotated: false positives are not errors.
  bool ignore_false_positives = false;
};

// "leigh2015" (the default for the leg_tracker_benchmarks bags): T = 0.75 m,
// d < T, any earlier match kept, transfers are switches;
// general_tracking_* bags scored inside bearing [-80 deg, 12 deg], following
// bags on the followed person only. "pymotmetrics": the same threshold and
// window with py-motmetrics' rules.
absl::StatusOr<EvalProtocol> ProtocolFor(const AnnotatedDataset& ds, const std::string& name);

struct EvalResult {
  evaluation::MotSummary mot;
  int64_t frames = 0;
  double median_ms_per_scan = 0;  // detection + tracking, wall clock
  double mean_ms_per_scan = 0;
};

// Runs detection and tracking over frames [first, first + count) (count 0 =
// to the end) and scores the people against the ground truth.
absl::StatusOr<EvalResult> Evaluate(const AnnotatedDataset& ds,
                                    const perception::LegClassifierInterface& classifier,
                                    const v1::PerceptionConfig& perception,
                                    const v1::TrackerConfig& tracker, const EvalProtocol& protocol,
                                    int first_frame = 0, int frame_count = 0,
                                    std::ostream* trace = nullptr);

}  // namespace legd::eval
