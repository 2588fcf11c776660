// A person walking past at 0.9 m, seen by a 5040-beam scan (0.071°). The
// default model's shape features do not depend on the beam spacing, so it
// detects on every beam; the paper's models learnt from leg_tracker's 0.35°
// scans and run at that resolution (every 5th beam), and miss the legs when
// made to classify every beam.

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

// Below any scan's own increment: every beam.
constexpr double kEveryBeam = 1e-9;

double TrackedShare(v1::ClassifierKind kind, double detection_increment_rad) {
  auto sc = sim::ParseScenario(
      "name: \"close\" lidar { samples_per_scan: 5040 } "
      "people { id: 1 speed_mps: 0.8 path { waypoints { x_m: 0.9 y_m: -2 } waypoints { x_m: 0.9 "
      "y_m: 2 } } }",
      "<test>");
  EXPECT_TRUE(sc.ok()) << sc.status();
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  config.mutable_perception()->mutable_classifier()->set_kind(kind);
  config.mutable_perception()->set_detection_angle_increment_rad(detection_increment_rad);
  auto classifier = model_store::LoadLegClassifier(config.perception().classifier());
  EXPECT_TRUE(classifier.ok());
  pipeline::PerceptionPipeline pipeline(config.perception(), config.tracker(),
                                        std::move(*classifier));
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

TEST(DenseScanDetectionTest, TheDefaultModelFindsCloseLegsOnEveryBeam) {
  // 0: the classifier's own resolution, for this model every beam.
  const double own = TrackedShare(v1::CLASSIFIER_KIND_DEFAULT, 0);
  std::printf("default, 0.9 m, 5040 beams, every beam: %.0f %% tracked\n", 100 * own);
  EXPECT_GE(own, 0.9);
}

TEST(DenseScanDetectionTest, ThePaperModelsRunAtTheirTrainingResolution) {
  const double own = TrackedShare(v1::CLASSIFIER_KIND_SVDD, 0);
  const double every_beam = TrackedShare(v1::CLASSIFIER_KIND_SVDD, kEveryBeam);
  std::printf("svdd, 0.9 m, 5040 beams: %.0f %% tracked at its resolution, %.0f %% on every beam\n",
              100 * own, 100 * every_beam);
  EXPECT_GE(own, 0.9);
  EXPECT_LT(every_beam, own - 0.2);
}

}  // namespace
}  // namespace legd
