// Augmented copies keep their label and group, vary range and resolution
// over the configured spans, and are the same for the same seed.

#include "tools/train/augmentation.h"

#include <cmath>

#include "gtest/gtest.h"
#include "server/perception/scan_segmenter.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::train {
namespace {

constexpr double kDeg = M_PI / 180;

std::vector<LabelledCluster> TwoLegsAndAWall() {
  LaserScan scan = perception::testing::EmptyScan(1029, -M_PI, 0.35 * kDeg);
  perception::testing::AddCircle(&scan, 2, 0, 0.06);
  perception::testing::AddCircle(&scan, 0, 3, 0.05);
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double a = scan.BeamAngle(i);
    if (a < -1.2 && a > -1.8)
      scan.ranges_m[i] = static_cast<float>(-2.5 / std::sin(a));  // y = -2.5
  }
  std::vector<LabelledCluster> out;
  int group = 0;
  for (auto& c : perception::SegmentScan(scan, perception::testing::LegSegmentation())) {
    LabelledCluster l;
    l.features = perception::ComputeFeatures(c, scan);
    l.is_leg = l.features.width_m < 0.2;
    l.group = group++;
    l.cluster = c;
    l.angle_increment_rad = scan.angle_increment_rad;
    out.push_back(l);
  }
  return out;
}

TEST(AugmentationTest, CopiesKeepLabelAndGroupAndSpanTheDraws) {
  const auto base = TwoLegsAndAWall();
  ASSERT_EQ(base.size(), 3u);
  AugmentOptions o;
  o.copies = 40;
  AugmentStats st;
  const auto out = Augment(base, o, perception::testing::LegSegmentation(), &st);
  EXPECT_EQ(st.drawn, 120);
  EXPECT_EQ(st.kept, static_cast<int>(out.size()));
  EXPECT_GT(st.kept, 80);
  double lo = 1e9, hi = 0, ilo = 1e9, ihi = 0;
  for (const auto& a : out) {
    ASSERT_GE(a.group, 0);
    ASSERT_LT(a.group, 3);
    EXPECT_EQ(a.is_leg, base[a.group].is_leg);
    lo = std::min(lo, a.range_m);
    hi = std::max(hi, a.range_m);
    ilo = std::min(ilo, a.angle_increment_rad);
    ihi = std::max(ihi, a.angle_increment_rad);
    EXPECT_TRUE(a.cluster.points.empty());
  }
  EXPECT_GE(lo, o.min_range_m);
  EXPECT_LE(hi, o.max_range_m);
  EXPECT_LT(lo, 2.0);
  EXPECT_GT(hi, 7.0);
  EXPECT_GE(ilo, o.min_increment_deg * kDeg);
  EXPECT_LE(ihi, o.max_increment_deg * kDeg);
  EXPECT_LT(ilo, 0.15 * kDeg);
  EXPECT_GT(ihi, 0.45 * kDeg);
}

TEST(AugmentationTest, TheSameSeedGivesTheSameCopiesAndAnotherDoesNot) {
  const auto base = TwoLegsAndAWall();
  AugmentOptions o;
  o.copies = 5;
  AugmentStats st;
  const auto a = Augment(base, o, perception::testing::LegSegmentation(), &st);
  const auto b = Augment(base, o, perception::testing::LegSegmentation(), &st);
  o.seed = 2;
  const auto c = Augment(base, o, perception::testing::LegSegmentation(), &st);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].features.shape_girth_m, b[i].features.shape_girth_m);
  ASSERT_FALSE(c.empty());
  EXPECT_NE(a[0].features.shape_girth_m, c[0].features.shape_girth_m);
  o.copies = 0;
  EXPECT_TRUE(Augment(base, o, perception::testing::LegSegmentation(), &st).empty());
}

}  // namespace
}  // namespace legd::train
