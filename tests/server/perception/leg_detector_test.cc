// Detection computes only the features its classifier says it reads
// (feature_needs); every shipped classifier must score each cluster exactly
// as it scores the cluster's full feature set, or a feature it reads was
// left at its default.

#include "server/perception/leg_detector.h"

#include <cmath>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/perception/leg_classifier_factory.h"
#include "server/perception/scan_segmenter.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::perception {
namespace {

constexpr double kDeg = M_PI / 180;

// Legs, chair legs, a pillar and a wall corner at several ranges, 0.25° beams.
LaserScan Room() {
  LaserScan scan = testing::EmptyScan(1440, -M_PI, 0.25 * kDeg);
  testing::AddCircle(&scan, 1.2, 0.3, 0.06);
  testing::AddCircle(&scan, 1.3, 0.55, 0.06);
  testing::AddCircle(&scan, 3.0, -1.0, 0.05);
  testing::AddCircle(&scan, -2.0, 2.0, 0.02);
  testing::AddCircle(&scan, -2.2, -1.5, 0.15);
  testing::AddCircle(&scan, 0.5, -4.0, 0.07);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = scan.BeamAngle(i);
    if (a > 2.0 && a < 2.6 && !std::isfinite(scan.ranges_m[i])) {
      scan.ranges_m[i] = static_cast<float>(4.0 / std::abs(std::cos(a - 2.3)));
    }
  }
  return scan;
}

TEST(LegDetectorTest, EveryClassifierScoresTheFeaturesItIsGivenAsTheFullSet) {
  const LaserScan scan = Room();
  const auto seg = testing::LegSegmentation();
  for (auto kind : {v1::CLASSIFIER_KIND_GEOMETRIC, v1::CLASSIFIER_KIND_SVDD,
                    v1::CLASSIFIER_KIND_DWSVDD, v1::CLASSIFIER_KIND_DEFAULT}) {
    v1::DaemonConfig config;
    MaterializeDefaults(&config);
    config.mutable_perception()->mutable_classifier()->set_kind(kind);
    auto classifier = model_store::LoadLegClassifier(config.perception().classifier());
    ASSERT_TRUE(classifier.ok()) << classifier.status();
    // No candidate gate: every cluster is classified.
    const auto candidates = DetectLegClusters(scan, seg, **classifier, 0.0);
    ASSERT_GE(candidates.size(), 6u);
    for (const auto& c : candidates) {
      const LegScore full = (*classifier)->Classify(ComputeFeatures(c.cluster, scan));
      EXPECT_EQ(c.score.score, full.score)
          << (*classifier)->name() << " at " << c.cluster.mean_x << ", " << c.cluster.mean_y;
      EXPECT_EQ(c.score.decision_value, full.decision_value) << (*classifier)->name();
    }
  }
}

}  // namespace
}  // namespace legd::perception
