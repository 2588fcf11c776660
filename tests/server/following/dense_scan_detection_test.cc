// A person walking past at 0.9 m, seen by a 5040-beam scan: the pipeline
// detects it at the model's resolution (every 5th beam), and mostly does
// not when it classifies every beam.

#include <cmath>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/pipeline/perception_pipeline.h"
#include "sim/scenario_loader.h"
#include "sim/sim_session.h"

namespace legd {
namespace {

double TrackedShare(double detection_increment_rad) {
  auto sc = sim::ParseScenario(
      "name: \"close\" lidar { samples_per_scan: 5040 } "
      "people { id: 1 speed_mps: 0.8 path { waypoints { x_m: 0.9 y_m: -2 } waypoints { x_m: 0.9 y_m: 2 } } }",
      "<test>");
  EXPECT_TRUE(sc.ok()) << sc.status();
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  config.mutable_perception()->set_detection_angle_increment_rad(detection_increment_rad);
  auto classifier = LoadLegClassifier(config.perception().classifier());
  EXPECT_TRUE(classifier.ok());
  PerceptionPipeline pipeline(config.perception(), config.tracker(), std::move(*classifier));
  sim::SimSession session(*sc, 1);
  int with_gt = 0, tracked = 0;
  for (int i = 0; i < 200; ++i) {  // 10 s
    const sim::SimScan s = session.Next();
    const auto out = pipeline.Process(sim::ToLaserScan(s, i, 30), Rigid2{});
    if (s.ground_truth.empty() || i < 20) continue;
    ++with_gt;
    for (const auto& p : out.people) {
      if (std::hypot(p.sensor_x - s.ground_truth[0].x, p.sensor_y - s.ground_truth[0].y) < 0.5) {
        ++tracked;
        break;
      }
    }
  }
  return static_cast<double>(tracked) / std::max(with_gt, 1);
}

TEST(DenseScanDetectionTest, CloseLegsAreFoundAtTheModelsResolution) {
  const double decimated = TrackedShare(0.0061359);
  const double every_beam = TrackedShare(0);
  std::printf("tracked at 0.9 m, 5040 beams: %.0f %% at the model's resolution, %.0f %% on every beam\n",
              100 * decimated, 100 * every_beam);
  EXPECT_GE(decimated, 0.9);
  EXPECT_LT(every_beam, decimated - 0.2);
}

}  // namespace
}  // namespace legd
