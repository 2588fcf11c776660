// Leave-one-bag-out folds: training-only clusters (augmented copies) join
// the training side of the folds that do not hold out their group, and are
// never scored.

#include "tools/train/cross_validation.h"

#include "gtest/gtest.h"

namespace legd::train {
namespace {

LabelledCluster Cluster(bool leg, int group, double tag) {
  LabelledCluster c;
  c.is_leg = leg;
  c.group = group;
  c.features.width_m = tag;  // which cluster this is, to find it again
  return c;
}

bool Holds(const std::vector<perception::ClusterFeatures>& v, double tag) {
  for (const auto& f : v) {
    if (f.width_m == tag) return true;
  }
  return false;
}

TEST(CrossValidationTest, TrainingOnlyClustersAreNeverHeldOut) {
  const std::vector<LabelledCluster> pos = {Cluster(true, 0, 1), Cluster(true, 1, 2)};
  const std::vector<LabelledCluster> neg = {Cluster(false, 10, 3), Cluster(false, 11, 4)};
  const std::vector<LabelledCluster> extra_pos = {Cluster(true, 0, 5), Cluster(true, 1, 6)};
  const std::vector<LabelledCluster> extra_neg = {Cluster(false, 10, 7)};
  const auto folds = MakeFolds(pos, neg, extra_pos, extra_neg);
  ASSERT_EQ(folds.size(), 2u);
  // Fold 0 holds out positive group 0 and negative group 10.
  EXPECT_TRUE(Holds(folds[0].test_pos, 1));
  EXPECT_FALSE(Holds(folds[0].test_pos, 5));
  EXPECT_FALSE(Holds(folds[0].train_pos, 5));  // its group is held out
  EXPECT_TRUE(Holds(folds[0].train_pos, 6));
  EXPECT_FALSE(Holds(folds[0].train_neg, 7));
  EXPECT_FALSE(Holds(folds[0].test_neg, 7));
  // Fold 1 holds out group 1 and negative group 11.
  EXPECT_TRUE(Holds(folds[1].train_pos, 5));
  EXPECT_FALSE(Holds(folds[1].train_pos, 6));
  EXPECT_TRUE(Holds(folds[1].train_neg, 7));
  for (const auto& f : folds) {
    EXPECT_EQ(f.test_pos.size(), 1u);
    EXPECT_EQ(f.test_neg.size(), 1u);
  }
  // Without them, the folds are the real clusters alone.
  const auto plain = MakeFolds(pos, neg);
  EXPECT_EQ(plain[0].train_pos.size(), 1u);
  EXPECT_EQ(plain[0].train_neg.size(), 1u);
}

}  // namespace
}  // namespace legd::train
