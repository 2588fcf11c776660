// One config at any scan rate: every tracker setting that waits is in
// seconds or metres, so the same walker is tracked alike by a laser turning
// 5, 10, 20 or 40 times a second (docs/accuracy.md, "Scan rate").

#include "server/pipeline/perception_pipeline.h"

#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "sim/lidar_simulator.h"
#include "sim/scenario_loader.h"
#include "sim/sim_session.h"

namespace legd::pipeline {
namespace {

struct Tracked {
  int scans = 0;           // with the walker in the ground truth
  int found = 0;           // of those, with a reported person within 0.5 m
  std::set<uint64_t> ids;  // the ids that found it
};

// One walker going back and forth 3 m in front of a generic 0.4° laser, 20 s.
Tracked TrackAt(int hz) {
  auto scenario = sim::ParseScenario(
      absl::StrCat("name: \"walker\" lidar { model: SIM_LIDAR_MODEL_GENERIC samples_per_scan: 900 "
                   "scan_frequency_hz: ",
                   hz,
                   " } "
                   "people { id: 1 speed_mps: 1.0 path { waypoints { x_m: 3 y_m: -2 } waypoints { "
                   "x_m: 3 y_m: 2 } } }"),
      "<test>");
  EXPECT_TRUE(scenario.ok()) << scenario.status();
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  auto classifier = model_store::LoadLegClassifier(config.perception().classifier());
  EXPECT_TRUE(classifier.ok()) << classifier.status();
  PerceptionPipeline pipeline(config.perception(), config.tracker(), std::move(*classifier));
  sim::SimSession session(*scenario, 1);
  Tracked t;
  for (int i = 0; i < 20 * hz; ++i) {
    const sim::SimScan s = session.Next();
    const auto out =
        pipeline.Process(sim::ToLaserScan(s, i, scenario->lidar().max_range_m()), s.robot);
    if (s.ground_truth.empty()) continue;
    ++t.scans;
    const auto& g = s.ground_truth.front();
    for (const auto& p : out.people) {
      if (std::hypot(p.sensor_x - g.x, p.sensor_y - g.y) <= 0.5) {
        ++t.found;
        t.ids.insert(p.id);
        break;
      }
    }
  }
  return t;
}

TEST(PerceptionPipelineTest, OneConfigTracksAWalkerAtEveryScanRate) {
  for (int hz : {5, 10, 20, 40}) {
    const Tracked t = TrackAt(hz);
    ASSERT_GT(t.scans, 15 * hz) << hz << " Hz";
    EXPECT_GE(t.found, 0.95 * t.scans) << hz << " Hz: found in " << t.found << " of " << t.scans;
    EXPECT_EQ(t.ids.size(), 1u) << hz << " Hz";
  }
}

}  // namespace
}  // namespace legd::pipeline
