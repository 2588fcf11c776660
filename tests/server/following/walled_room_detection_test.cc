// A person walking 1-2 m in front of a wall, seen by the simulated R2000
// (every beam returns): the default model, trained on scans where a leg's
// neighbouring beams mostly had no return, finds these legs when the shadow
// filter gives it scans like that, and mostly does not without it.

#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/pipeline/perception_pipeline.h"
#include "sim/scenario_loader.h"
#include "sim/sim_session.h"

namespace legd {
namespace {

// The share of the person's leg clusters (mean within 0.1 m of a true leg)
// the classifier accepts.
double AcceptedLegShare(bool shadow_filter) {
  auto sc = sim::ParseScenario(
      "name: \"walled\" lidar { samples_per_scan: 900 range_noise_m: 0.01 } "
      "walls { from { x_m: 3 y_m: -4 } to { x_m: 3 y_m: 4 } } "
      "people { id: 1 speed_mps: 0.8 path { waypoints { x_m: 1.5 y_m: -2 } waypoints { x_m: 1.2 "
      "y_m: 2 } } }",
      "<test>");
  EXPECT_TRUE(sc.ok()) << sc.status();
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  config.mutable_perception()->mutable_shadow_filter()->set_enabled(shadow_filter);
  auto classifier = model_store::LoadLegClassifier(config.perception().classifier());
  EXPECT_TRUE(classifier.ok());
  pipeline::PerceptionPipeline pipeline(config.perception(), config.tracker(),
                                        std::move(*classifier));
  sim::SimSession session(*sc, 1);
  int legs = 0, accepted = 0;
  for (int i = 0; i < 100; ++i) {  // 5 s
    const sim::SimScan s = session.Next();
    const auto out = pipeline.Process(sim::ToLaserScan(s, i, 30), Rigid2{});
    sim::Vec2 left, right;
    session.world().people().front().Legs(&left, &right);
    for (const sim::Vec2& leg : {left, right}) {
      for (const auto& c : out.clusters) {
        if (std::hypot(c.cluster.mean_x - leg.x, c.cluster.mean_y - leg.y) < 0.1) {
          ++legs;
          accepted += c.score.is_leg;
          break;
        }
      }
    }
  }
  EXPECT_GT(legs, 100);
  return static_cast<double>(accepted) / std::max(legs, 1);
}

TEST(WalledRoomDetectionTest, TheShadowFilterShowsTheModelLegsAsItLearntThem) {
  const double filtered = AcceptedLegShare(true);
  const double raw = AcceptedLegShare(false);
  std::printf("legs accepted 1.2-1.5 m before a wall: %.0f %% filtered, %.0f %% raw\n",
              100 * filtered, 100 * raw);
  EXPECT_GE(filtered, raw + 0.3);
}

}  // namespace
}  // namespace legd
