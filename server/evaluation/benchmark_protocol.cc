#include "server/evaluation/benchmark_protocol.h"

#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace legd::evaluation {

absl::StatusOr<BenchmarkProtocol> ProtocolFor(const std::string& path, const std::string& name) {
  BenchmarkProtocol p;
  p.name = name;
  if (name == "leigh2015") {
    p.conventions = MotConventions::Leigh2015();
  } else if (name == "pymotmetrics") {
    p.conventions = MotConventions::PyMotMetrics(0.75);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown protocol '", name, "' (want leigh2015 or pymotmetrics)"));
  }
  if (absl::StrContains(path, "general_tracking")) {
    constexpr double kDeg = M_PI / 180.0;
    p.conventions.bearing_window_rad = std::make_pair(-80 * kDeg, 12 * kDeg);
  }
  p.ignore_false_positives = absl::StrContains(path, "following");
  return p;
}

}  // namespace legd::evaluation
