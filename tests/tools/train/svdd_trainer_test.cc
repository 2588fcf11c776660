#include "tools/train/svdd_trainer.h"

#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/perception/leg_classifier_factory.h"
#include "server/perception/model_codec.h"
#include "server/perception/svdd/svdd_classifier.h"
#include "tools/train/roc.h"

namespace legd::train {
namespace {

using perception::ClusterFeatures;
using ::testing::HasSubstr;

// Leg-like (G, W) samples around (0.2, 0.12) and clutter elsewhere.
std::vector<ClusterFeatures> Samples(std::mt19937* rng, int n, double g, double w, double s) {
  std::normal_distribution<double> d(0, s);
  std::vector<ClusterFeatures> out(n);
  for (auto& f : out) {
    f.girth_m = g + d(*rng);
    f.width_m = w + d(*rng);
    f.num_points = 6;
  }
  return out;
}

TEST(SvddTrainerTest, DwsvddWithAllRhoOneEqualsSvdd) {
  std::mt19937 rng(1);
  const auto pos = Samples(&rng, 80, 0.2, 0.12, 0.03);
  SvddTrainOptions o;
  o.kind = v1::MODEL_KIND_SVDD;
  auto svdd = TrainSvdd(pos, {}, o);
  ASSERT_TRUE(svdd.ok()) << svdd.status();
  o.kind = v1::MODEL_KIND_DWSVDD;
  auto dw = TrainSvddWithDensity(pos, {}, o, {std::vector<double>(pos.size(), 1.0), {}});
  ASSERT_TRUE(dw.ok()) << dw.status();
  EXPECT_DOUBLE_EQ(dw->r_squared(), svdd->r_squared());
  ASSERT_EQ(dw->support_vectors_size(), svdd->support_vectors_size());
  for (int i = 0; i < dw->support_vectors_size(); ++i) {
    EXPECT_DOUBLE_EQ(dw->support_vectors(i).coefficient(), svdd->support_vectors(i).coefficient());
  }
  // And the real density weights do change the solution.
  auto dw_real = TrainSvdd(pos, {}, o);
  ASSERT_TRUE(dw_real.ok());
  EXPECT_NE(dw_real->r_squared(), svdd->r_squared());
}

TEST(SvddTrainerTest, SeparatesLegsFromClutterAndIsReproducible) {
  std::mt19937 rng(2);
  const auto pos = Samples(&rng, 150, 0.2, 0.12, 0.03);
  auto neg = Samples(&rng, 150, 0.6, 0.5, 0.1);
  const auto neg2 = Samples(&rng, 150, 0.05, 0.03, 0.01);
  neg.insert(neg.end(), neg2.begin(), neg2.end());
  for (auto kind : {v1::MODEL_KIND_SVDD, v1::MODEL_KIND_DWSVDD, v1::MODEL_KIND_DEFAULT}) {
    SvddTrainOptions o;
    o.kind = kind;
    o.max_negatives = 200;
    o.seed = 42;
    auto m = TrainSvdd(pos, neg, o);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_GT(m->support_vectors_size(), 0);
    EXPECT_GT(m->score_slope(), 0);
    auto again = TrainSvdd(pos, neg, o);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(perception::EncodeLegModel(*m), perception::EncodeLegModel(*again))
        << "same seed, same model";
    auto clf = perception::SvddClassifier::Create(*m, 0.5);
    ASSERT_TRUE(clf.ok()) << clf.status();
    std::vector<double> sp, sn;
    const auto test_pos = Samples(&rng, 100, 0.2, 0.12, 0.03);
    const auto test_neg = Samples(&rng, 100, 0.6, 0.5, 0.1);
    int tp = 0;
    for (const auto& f : test_pos) {
      const auto s = (*clf)->Classify(f);
      EXPECT_GE(s.score, 0);
      EXPECT_LE(s.score, 1);
      EXPECT_GE(s.density_weight, 0);
      EXPECT_LE(s.density_weight, 1);
      EXPECT_EQ(s.is_leg, s.decision_value >= 0) << "score 0.5 is the model's own decision";
      sp.push_back(s.decision_value);
      tp += s.is_leg;
    }
    for (const auto& f : test_neg) sn.push_back((*clf)->Classify(f).decision_value);
    EXPECT_GT(RocAuc(sp, sn), 0.97) << v1::ModelKind_Name(kind);
    EXPECT_GT(tp, 60) << v1::ModelKind_Name(kind);
  }
}

TEST(SvddTrainerTest, DegenerateTrainingData) {
  std::vector<ClusterFeatures> same(10);
  for (auto& f : same) {
    f.girth_m = 0.2;
    f.width_m = 0.1;
  }
  SvddTrainOptions o;
  o.kind = v1::MODEL_KIND_DWSVDD;
  auto m = TrainSvdd(same, {}, o);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_TRUE(std::isfinite(m->r_squared()));
  auto clf = perception::SvddClassifier::Create(*m, 0.5);
  ASSERT_TRUE(clf.ok());
  const auto s = (*clf)->Classify(same[0]);
  EXPECT_TRUE(std::isfinite(s.score));

  EXPECT_FALSE(TrainSvdd({same[0]}, {}, o).ok());  // one sample
  o.nu = 0;
  EXPECT_FALSE(TrainSvdd(same, {}, o).ok());
}

TEST(LegClassifierFactoryTest, KindAndModelMustAgree) {
  v1::ClassifierConfig cfg;
  cfg.set_kind(v1::CLASSIFIER_KIND_DWSVDD);
  EXPECT_FALSE(perception::CreateLegClassifier(cfg, nullptr).ok());
  std::mt19937 rng(3);
  SvddTrainOptions o;
  o.kind = v1::MODEL_KIND_SVDD;
  auto m = TrainSvdd(Samples(&rng, 30, 0.2, 0.1, 0.02), {}, o);
  ASSERT_TRUE(m.ok());
  auto c = perception::CreateLegClassifier(cfg, &*m);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr("MODEL_KIND_SVDD"));
  cfg.set_kind(v1::CLASSIFIER_KIND_SVDD);
  c = perception::CreateLegClassifier(cfg, &*m);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ((*c)->name(), "svdd");
  cfg.set_kind(v1::CLASSIFIER_KIND_GEOMETRIC);
  EXPECT_TRUE(perception::CreateLegClassifier(cfg, nullptr).ok());
  // A malformed model is refused.
  v1::LegModel bad = *m;
  bad.mutable_support_vectors(0)->add_x(1.0);
  cfg.set_kind(v1::CLASSIFIER_KIND_SVDD);
  EXPECT_FALSE(perception::CreateLegClassifier(cfg, &bad).ok());
}

TEST(RocTest, KnownValues) {
  EXPECT_DOUBLE_EQ(RocAuc({3, 4}, {1, 2}), 1.0);
  EXPECT_DOUBLE_EQ(RocAuc({1, 2}, {3, 4}), 0.0);
  EXPECT_DOUBLE_EQ(RocAuc({1, 1}, {1, 1}), 0.5);
  EXPECT_DOUBLE_EQ(RocAuc({2, 4}, {1, 3}), 0.75);
  EXPECT_DOUBLE_EQ(RocAuc({}, {1}), 0.5);
  // 10 negatives 0..9; at 10 % FPR the threshold is the 2nd highest negative (8).
  std::vector<double> neg;
  for (int i = 0; i < 10; ++i) neg.push_back(i);
  EXPECT_DOUBLE_EQ(TprAtFpr({8.5, 9.5, 7}, neg, 0.1), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(TprAtFpr({8.5, 9.5, 7}, neg, 0.0), 1.0 / 3.0);
}

}  // namespace
}  // namespace legd::train
