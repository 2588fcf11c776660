#include "server/perception/svdd/density_weight.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::perception {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

RowMatrix Points(std::initializer_list<std::initializer_list<double>> rows) {
  RowMatrix m(static_cast<int>(rows.size()), static_cast<int>(rows.begin()->size()));
  int i = 0;
  for (const auto& r : rows) {
    int j = 0;
    for (double v : r) m(i, j++) = v;
    ++i;
  }
  return m;
}

TEST(DensityWeightTest, KthNeighbourDistancesOnALine) {
  // 0, 1, 3, 7 on a line: nearest others 1, 1, 2, 4; second nearest 3, 2, 3, 6.
  const RowMatrix x = Points({{0}, {1}, {3}, {7}});
  auto d1 = KthNeighbourDistances(x, 1);
  ASSERT_TRUE(d1.ok()) << d1.status();
  EXPECT_THAT(*d1, ElementsAre(1, 1, 2, 4));
  auto d2 = KthNeighbourDistances(x, 2);
  ASSERT_TRUE(d2.ok());
  EXPECT_THAT(*d2, ElementsAre(3, 2, 3, 6));
}

TEST(DensityWeightTest, KthNeighbourDistancesAreEuclideanAndSkipThePointItself) {
  const RowMatrix x = Points({{0, 0}, {3, 4}, {0, 0}});
  auto d = KthNeighbourDistances(x, 1);
  ASSERT_TRUE(d.ok());
  // The two coincident points are each other's nearest (0), not themselves.
  EXPECT_THAT(*d, ElementsAre(0, 5, 0));
}

TEST(DensityWeightTest, KthNeighbourDistancesRefuseTooFewSamplesOrKZero) {
  const RowMatrix x = Points({{0}, {1}});
  EXPECT_THAT(std::string(KthNeighbourDistances(x, 2).status().message()),
              HasSubstr("need more than k = 2"));
  EXPECT_FALSE(KthNeighbourDistances(x, 0).ok());
  EXPECT_TRUE(KthNeighbourDistances(x, 1).ok());
}

TEST(DensityWeightTest, WeightsFollowEquationTwo) {
  // rho_i = 1 - d_i / max d: the sparsest sample gets 0.
  EXPECT_THAT(DensityWeights({1, 1, 2, 4}), ElementsAre(0.75, 0.75, 0.5, 0.0));
  EXPECT_THAT(DensityWeights({}), ElementsAre());
}

TEST(DensityWeightTest, EqualDistancesWeighAlike) {
  EXPECT_THAT(DensityWeights({2, 2, 2}), ElementsAre(1, 1, 1));
  EXPECT_THAT(DensityWeights({0, 0}), ElementsAre(1, 1));
}

TEST(DensityWeightTest, WeightOfANewPointAgainstAReference) {
  const RowMatrix ref = Points({{0, 0}, {1, 0}, {10, 0}});
  const double at_origin[] = {0, 0};
  // Nearest reference 0 away: rho 1; second nearest 1 of d_max 4: 0.75.
  EXPECT_DOUBLE_EQ(DensityWeightOf(at_origin, ref, 1, 4), 1.0);
  EXPECT_DOUBLE_EQ(DensityWeightOf(at_origin, ref, 2, 4), 0.75);
  const double far[] = {0, 8};
  EXPECT_DOUBLE_EQ(DensityWeightOf(far, ref, 1, 4), 0.0);  // clamped, not -1
  // k beyond the reference is capped at its size: the farthest, 10 away.
  EXPECT_THAT(DensityWeightOf(at_origin, ref, 9, 20), DoubleNear(1 - 10.0 / 20, 1e-12));
  // Nothing to weigh against: every point weighs 1.
  EXPECT_DOUBLE_EQ(DensityWeightOf(far, RowMatrix(0, 2), 1, 4), 1.0);
  EXPECT_DOUBLE_EQ(DensityWeightOf(far, ref, 1, 0), 1.0);
}

}  // namespace
}  // namespace legd::perception
