#pragma once

#include <memory>
#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "drivers/bag/annotated_bag.h"
#include "legd/v1/perception.pb.h"
#include "legd/v1/tracking.pb.h"
#include "server/evaluation/benchmark_protocol.h"
#include "server/evaluation/clear_mot.h"
#include "server/perception/leg_classifier_interface.h"

namespace legd::eval {

using EvalProtocol = evaluation::BenchmarkProtocol;

struct EvalResult {
  evaluation::MotSummary mot;
  int64_t frames = 0;
  double median_ms_per_scan = 0;  // detection + tracking, wall clock
  double mean_ms_per_scan = 0;
};

// Runs detection and tracking over frames [first, first + count) (count 0 =
// to the end) and scores the people against the ground truth.
absl::StatusOr<EvalResult> Evaluate(const bag::AnnotatedDataset& ds,
                                    std::unique_ptr<perception::LegClassifierInterface> classifier,
                                    const v1::PerceptionConfig& perception,
                                    const v1::TrackerConfig& tracker, const EvalProtocol& protocol,
                                    int first_frame = 0, int frame_count = 0,
                                    std::ostream* trace = nullptr);

}  // namespace legd::eval
