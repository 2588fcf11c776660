// Per-scan cost of the following controller on a synthetic room scan
// (bench/synthetic_scan.h): the common step on a free path, and the step
// that searches for a detour (a post 0.47 m ahead, just outside the
// clearance, caps the arc, so the navigation field is built and every arc
// is judged).

#include <benchmark/benchmark.h>

#include <cmath>

#include "bench/synthetic_scan.h"
#include "proto/config_rules.h"
#include "server/following/following_controller.h"

namespace {

using legd::following::FollowingController;
using legd::following::FollowTarget;

legd::v1::FollowingControllerConfig Defaults() {
  legd::v1::FollowingControllerConfig c;
  legd::MaterializeDefaults(&c);
  return c;
}

absl::Time T(double s) { return absl::UnixEpoch() + absl::Seconds(s); }

// The room scan with the beams within 3° of straight ahead cut at 0.47 m.
legd::LaserScan PostAhead() {
  auto scan = legd::bench::SyntheticR2000Scan(3600, 1);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = std::remainder(scan.angle_min_rad + i * scan.angle_increment_rad, 2 * M_PI);
    if (std::abs(a) < 3 * M_PI / 180) scan.ranges_m[i] = 0.47f;
  }
  return scan;
}

void BM_Controller_FreePath(benchmark::State& state) {
  // Nothing within reach ahead: the room's nearest objects are 0.8 m away
  // or more, the target straight ahead at 1.5 m.
  auto scan = legd::bench::SyntheticR2000Scan(3600, 1);
  FollowingController c(Defaults());
  double t = 0;
  for (auto _ : state) {
    auto s = c.Update(T(t += 0.05), FollowTarget{1.5, 0.0, 0.0}, scan);
    benchmark::DoNotOptimize(s);
  }
}

void BM_Controller_DetourSearch(benchmark::State& state) {
  const auto scan = PostAhead();
  for (auto _ : state) {
    // From rest (a fresh controller, its first step untimed), the second
    // scan wants to move and finds the way blocked: that step is timed.
    state.PauseTiming();
    FollowingController c(Defaults());
    c.Update(T(0), FollowTarget{4.5, 0.0, 0.0}, scan);
    state.ResumeTiming();
    auto s = c.Update(T(0.05), FollowTarget{4.5, 0.0, 0.0}, scan);
    // Capped by the stop zone with a target: the detour search ran, whether
    // it then steered round (kDetour) or kept the arc (kSlowDown).
    if (s.limit_reason != legd::following::LimitReason::kDetour &&
        s.limit_reason != legd::following::LimitReason::kSlowDown) {
      state.SkipWithError(legd::following::LimitReasonName(s.limit_reason));
      break;
    }
    benchmark::DoNotOptimize(s);
  }
}

BENCHMARK(BM_Controller_FreePath)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Controller_DetourSearch)->Unit(benchmark::kMicrosecond);

}  // namespace
