#include "client/mount_check.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"

namespace legd::client {
namespace {

double Median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return (*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)) + upper) / 2;
}

// Wrapped into (-pi, pi].
double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

absl::StatusOr<MountCheck> MountCheck::Create(double expected_x_m, double expected_y_m,
                                              double radius_m) {
  if (!std::isfinite(expected_x_m) || !std::isfinite(expected_y_m) ||
      std::hypot(expected_x_m, expected_y_m) < 0.5) {
    return absl::InvalidArgumentError(
        "mount-check: the post must stand at least 0.5 m from the base's origin");
  }
  if (!(radius_m > 0) || !std::isfinite(radius_m)) {
    return absl::InvalidArgumentError("mount-check: --radius_m must be > 0");
  }
  return MountCheck(expected_x_m, expected_y_m, radius_m);
}

void MountCheck::Add(const v1::LegClusterFrame& frame) {
  ++scans_;
  const v1::LegCluster* best = nullptr;
  double best_d = radius_;
  for (const auto& c : frame.clusters()) {
    const double d = std::hypot(c.x_m() - x_, c.y_m() - y_);
    if (d <= best_d) {
      best_d = d;
      best = &c;
    }
  }
  if (best == nullptr) return;
  xs_.push_back(best->x_m());
  ys_.push_back(best->y_m());
}

absl::StatusOr<MountCheck::Result> MountCheck::Finish() const {
  if (xs_.empty()) {
    return absl::NotFoundError(
        absl::StrFormat("mount-check: in %d scan(s) nothing within %.2f m of (%.2f, %.2f) in the "
                        "base frame: is the post there, "
                        "and is the mount more than that far off?",
                        scans_, radius_, x_, y_));
  }
  Result r;
  r.scans = scans_;
  r.seen = static_cast<int>(xs_.size());
  r.seen_x_m = Median(xs_);
  r.seen_y_m = Median(ys_);
  r.error_x_m = r.seen_x_m - x_;
  r.error_y_m = r.seen_y_m - y_;
  r.range_error_m = std::hypot(r.seen_x_m, r.seen_y_m) - std::hypot(x_, y_);
  r.bearing_error_rad = Wrap(std::atan2(r.seen_y_m, r.seen_x_m) - std::atan2(y_, x_));
  return r;
}

std::string MountCheck::Describe(const Result& r, double expected_x_m, double expected_y_m) {
  return absl::StrFormat(
      "post expected at (%.3f, %.3f) m, seen at (%.3f, %.3f) m in the base frame (median of %d of "
      "%d scans)\n"
      "error: %+.3f m ahead, %+.3f m left; from the base's origin %+.3f m in range, %+.2f deg in "
      "bearing",
      expected_x_m, expected_y_m, r.seen_x_m, r.seen_y_m, r.seen, r.scans, r.error_x_m, r.error_y_m,
      r.range_error_m, r.bearing_error_rad * 180 / M_PI);
}

nlohmann::ordered_json MountCheck::Json(const Result& r, double expected_x_m, double expected_y_m) {
  return {{"expected_x_m", expected_x_m},
          {"expected_y_m", expected_y_m},
          {"seen_x_m", r.seen_x_m},
          {"seen_y_m", r.seen_y_m},
          {"error_x_m", r.error_x_m},
          {"error_y_m", r.error_y_m},
          {"range_error_m", r.range_error_m},
          {"bearing_error_deg", r.bearing_error_rad * 180 / M_PI},
          {"scans", r.scans},
          {"seen", r.seen}};
}

absl::StatusOr<std::pair<double, double>> ParsePlace(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  double x = 0;
  double y = 0;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &x) || !absl::SimpleAtod(parts[1], &y) ||
      !std::isfinite(x) || !std::isfinite(y)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "mount-check: '%s' is not X,Y in metres (e.g. 2.0,0 for a post 2 m straight ahead)", text));
  }
  return std::make_pair(x, y);
}

}  // namespace legd::client
