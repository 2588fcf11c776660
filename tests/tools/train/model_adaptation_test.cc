// Retraining a model with the settings it records, on its data plus a new
// laser's: the new laser's legs are learnt, and both are measured.

#include "tools/train/model_adaptation.h"

#include <random>

#include "gtest/gtest.h"

namespace legd::train {
namespace {

std::vector<LabelledCluster> Clusters(std::mt19937* rng, int n, double girth, double width,
                                      bool leg, int group) {
  std::normal_distribution<double> d(0, 0.02);
  std::vector<LabelledCluster> out(n);
  for (auto& c : out) {
    c.features.girth_m = girth + d(*rng);
    c.features.width_m = width + d(*rng);
    c.features.num_points = 6;
    c.is_leg = leg;
    c.group = group;
  }
  return out;
}

std::vector<perception::ClusterFeatures> Features(const std::vector<LabelledCluster>& v) {
  std::vector<perception::ClusterFeatures> out;
  for (const auto& c : v) out.push_back(c.features);
  return out;
}

SvddTrainOptions PaperDefault() {
  SvddTrainOptions o;
  o.kind = v1::MODEL_KIND_DEFAULT;
  o.feature_set = perception::FeatureSet::kPaper;
  o.nu = 0.1;
  o.gamma = 0.7;
  o.knn_k = 7;
  o.negative_c_ratio = 0.5;
  o.seed = 3;
  return o;
}

TEST(ModelAdaptationTest, TheSettingsAModelRecordsAreTheOnesItWasTrainedWith) {
  std::mt19937 rng(1);
  const auto pos = Clusters(&rng, 60, 0.2, 0.12, true, 0),
             neg = Clusters(&rng, 60, 0.5, 0.3, false, 10);
  auto m = TrainSvdd(Features(pos), Features(neg), PaperDefault());
  ASSERT_TRUE(m.ok()) << m.status();
  auto o = TrainOptionsOf(*m);
  ASSERT_TRUE(o.ok()) << o.status();
  EXPECT_EQ(o->kind, v1::MODEL_KIND_DEFAULT);
  EXPECT_EQ(o->feature_set, perception::FeatureSet::kPaper);
  EXPECT_NEAR(o->nu, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(o->gamma, 0.7);
  EXPECT_EQ(o->knn_k, 7);
  EXPECT_DOUBLE_EQ(o->negative_c_ratio, 0.5);
  EXPECT_EQ(o->seed, 3u);
  EXPECT_FALSE(TrainOptionsOf(v1::LegModel()).ok());
}

TEST(ModelAdaptationTest, LearnsTheNewLasersLegsAndMeasuresWhatItCosts) {
  std::mt19937 rng(2);
  // The shipped set: two bags of legs, two lasers of clutter.
  auto pos = Clusters(&rng, 50, 0.2, 0.12, true, 0), neg = Clusters(&rng, 60, 0.5, 0.3, false, 10);
  for (auto& c : Clusters(&rng, 50, 0.2, 0.12, true, 1)) pos.push_back(c);
  for (auto& c : Clusters(&rng, 60, 0.5, 0.3, false, 11)) neg.push_back(c);
  auto base = TrainSvdd(Features(pos), Features(neg), PaperDefault());
  ASSERT_TRUE(base.ok()) << base.status();
  // The new laser sees legs larger (girth 0.32, width 0.2) than the shipped set's.
  SelfLabels rec;
  rec.positives = Clusters(&rng, 60, 0.32, 0.2, true, 1000);
  rec.negatives = Clusters(&rng, 60, 0.5, 0.3, false, 1000);
  rec.held_out_positives = Clusters(&rng, 40, 0.32, 0.2, true, 1000);
  rec.held_out_negatives = Clusters(&rng, 40, 0.5, 0.3, false, 1000);
  auto r = AdaptModel(*base, pos, neg, rec);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_LT(r->held_out_before.decision_tpr, 0.3);
  EXPECT_GT(r->held_out_after.decision_tpr, 0.6);
  EXPECT_GT(r->held_out_after.roc_auc, r->held_out_before.roc_auc);
  // The old lasers' legs are still told from clutter.
  EXPECT_GT(r->shipped_before.roc_auc, 0.95);
  EXPECT_GT(r->shipped_after.roc_auc, 0.9);
  EXPECT_EQ(r->model.kind(), v1::MODEL_KIND_DEFAULT);
  EXPECT_EQ(r->model.summary().num_positives(), pos.size() + rec.positives.size());
}

TEST(ModelAdaptationTest, ThinningKeepsASeededDrawInOrderAndTheHeldOutWhole) {
  std::mt19937 rng(4);
  SelfLabels rec;
  rec.positives = Clusters(&rng, 50, 0.3, 0.2, true, 1000);
  for (size_t i = 0; i < rec.positives.size(); ++i)
    rec.positives[i].range_m = static_cast<double>(i);
  rec.negatives = Clusters(&rng, 10, 0.5, 0.3, false, 1000);
  rec.held_out_positives = Clusters(&rng, 30, 0.3, 0.2, true, 1000);
  SelfLabels again = rec;
  ThinLabels(&rec, 20, 100, 7);
  ThinLabels(&again, 20, 100, 7);
  ASSERT_EQ(rec.positives.size(), 20u);
  EXPECT_EQ(rec.negatives.size(), 10u) << "fewer than the cap: all kept";
  EXPECT_EQ(rec.held_out_positives.size(), 30u);
  for (size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(rec.positives[i].range_m, again.positives[i].range_m) << "seeded";
    if (i > 0) {
      EXPECT_LT(rec.positives[i - 1].range_m, rec.positives[i].range_m) << "in recording order";
    }
  }
  EXPECT_GT(rec.positives.back().range_m - rec.positives.front().range_m, 30)
      << "drawn from the whole recording";
}

TEST(ModelAdaptationTest, RefusesRecordingsWithoutBothLabels) {
  std::mt19937 rng(3);
  const auto pos = Clusters(&rng, 40, 0.2, 0.12, true, 0),
             neg = Clusters(&rng, 40, 0.5, 0.3, false, 10);
  auto base = TrainSvdd(Features(pos), Features(neg), PaperDefault());
  ASSERT_TRUE(base.ok()) << base.status();
  SelfLabels rec;
  rec.positives = Clusters(&rng, 10, 0.3, 0.2, true, 1000);
  const auto r = AdaptModel(*base, pos, neg, rec);
  EXPECT_EQ(r.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("0 clutter clusters"), std::string::npos) << r.status();
}

}  // namespace
}  // namespace legd::train
