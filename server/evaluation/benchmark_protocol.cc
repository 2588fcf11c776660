#include "server/evaluation/benchmark_protocol.h"

#include <cmath>
#include <filesystem>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace legd::evaluation {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

// The annotated bags of angusleigh/leg_tracker_benchmarks and how their
// authors' clear_mot launch files score them.
struct KnownDataset {
  const char* stem;
  Annotated annotated;
  std::optional<std::pair<double, double>> bearing_window_deg;
};
const KnownDataset kKnown[] = {
    {"general_tracking_moving_1", Annotated::kAll, std::make_pair(-80.0, 12.0)},
    {"person_following_outdoor_1", Annotated::kTarget, std::nullopt},
};

// The file name without folders or the .bag/.zip suffixes (and, for a
// URI, without its query).
std::string Stem(std::string path) {
  if (absl::StrContains(path, "://")) path = path.substr(0, path.find('?'));
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* suffix : {".zip", ".bag"}) name = std::string(absl::StripSuffix(name, suffix));
  return name;
}

}  // namespace

absl::StatusOr<Annotated> ParseAnnotated(const std::string& text) {
  if (text == "all") return Annotated::kAll;
  if (text == "target") return Annotated::kTarget;
  return absl::InvalidArgumentError(
      absl::StrCat("--annotated: '", text, "' is neither all nor target"));
}

absl::StatusOr<std::pair<double, double>> ParseBearingWindowDeg(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  double lo = 0, hi = 0;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &lo) || !absl::SimpleAtod(parts[1], &hi) ||
      !std::isfinite(lo) || !std::isfinite(hi)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--bearing_window_deg: '", text, "' is not LO,HI in degrees (e.g. -80,12)"));
  }
  if (lo < -180 || hi > 180 || lo >= hi) {
    return absl::InvalidArgumentError(
        absl::StrCat("--bearing_window_deg: ", lo, ",", hi, " must have -180 <= LO < HI <= 180"));
  }
  return std::make_pair(lo, hi);
}

absl::StatusOr<BenchmarkProtocol> ResolveProtocol(const std::string& path, const std::string& name,
                                                  const ScoringChoice& choice,
                                                  bool refuse_unknown) {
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
  std::optional<Annotated> annotated;
  std::optional<std::pair<double, double>> window;
  std::vector<std::string> from;
  const KnownDataset* known = nullptr;
  const std::string stem = Stem(path);
  for (const KnownDataset& k : kKnown) {
    if (stem == k.stem) known = &k;
  }
  const bool simulated = absl::StartsWith(path, "sim://");
  if (choice.annotated) {
    annotated = choice.annotated;
    from.push_back("--annotated");
  }
  if (choice.bearing_window_deg) {
    window = choice.bearing_window_deg;
    from.push_back("--bearing_window_deg");
  }
  if (known != nullptr && (!annotated || !choice.bearing_window_deg)) {
    if (!annotated) annotated = known->annotated;
    if (!choice.bearing_window_deg) window = known->bearing_window_deg;
    from.push_back(absl::StrCat("leg_tracker_benchmarks defaults for ", known->stem));
  } else if (simulated && !annotated) {
    annotated = Annotated::kAll;
    from.push_back("simulation: everyone annotated");
  }
  if (!annotated) {
    if (refuse_unknown) {
      return absl::InvalidArgumentError(absl::StrCat(
          "cannot tell how ", path,
          " is annotated: give --annotated=all (every visible person) or --annotated=target (only "
          "the "
          "followed person), and --bearing_window_deg=LO,HI if only a sector is annotated"));
    }
    annotated = Annotated::kAll;
    from.push_back("assumed: everyone annotated");
  }
  p.annotated = *annotated;
  p.bearing_window_deg = window;
  if (window)
    p.conventions.bearing_window_rad =
        std::make_pair(window->first * kRadPerDeg, window->second * kRadPerDeg);
  p.chosen_by = absl::StrJoin(from, ", ");
  return p;
}

}  // namespace legd::evaluation
