#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "server/evaluation/clear_mot.h"

namespace legd::evaluation {

// How an annotated dataset is scored, the same in legd-eval and in the
// daemon's online counters.
struct BenchmarkProtocol {
  std::string name;
  MotConventions conventions;
  // Only the followed person is annotated: false positives are not errors.
  bool ignore_false_positives = false;
};

// "leigh2015" (the default for the leg_tracker_benchmarks bags): T = 0.75 m,
// d < T, any earlier match kept, transfers are switches; general_tracking_*
// datasets scored inside bearing [-80 deg, 12 deg], *following* datasets on
// the followed person only. "pymotmetrics": the same threshold and window
// with py-motmetrics' rules. The dataset is recognised by its path.
absl::StatusOr<BenchmarkProtocol> ProtocolFor(const std::string& dataset_path,
                                              const std::string& name);

}  // namespace legd::evaluation
