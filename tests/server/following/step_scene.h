#pragma once

// One following step's scene for the stage tests: a 720-beam scan, the
// target, the config, and the Surroundings and DetourPlanner built from them.

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "server/following/detour_planner.h"
#include "server/following/surroundings.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::following::testing {

inline LaserScan FullCircleScan() {
  return perception::testing::EmptyScan(720, -M_PI, 2 * M_PI / 720);
}

// A post of 0.1 m radius at (x, y).
inline LaserScan PostAt(double x, double y) {
  LaserScan scan = FullCircleScan();
  perception::testing::AddCircle(&scan, x, y, 0.1);
  return scan;
}

struct StepScene {
  StepScene(LaserScan s, std::optional<FollowTarget> t, v1::FollowingControllerConfig c = {})
      : scan(std::move(s)),
        scans{MountedScan{&scan, {}}},
        target(t),
        config(std::move(c)),
        around(scans, target, Surroundings::Config::From(config)),
        planner(DetourPlanner::Config::From(config)) {}
  StepScene(const StepScene&) = delete;
  StepScene& operator=(const StepScene&) = delete;

  LaserScan scan;
  std::vector<MountedScan> scans;  // the one scan, at the base origin
  std::optional<FollowTarget> target;
  v1::FollowingControllerConfig config;
  Surroundings around;
  DetourPlanner planner;
};

}  // namespace legd::following::testing
