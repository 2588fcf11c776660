// The target's look: averages per cue, the share of wide scans, and what
// fits the learnt signature and what does not.

#include "server/following/target_signature.h"

#include "gtest/gtest.h"

namespace legd::following {
namespace {

using tracking::TrackedPerson;

// A person walking at `speed` along x whose legs this scan look `width` wide
// and `spacing` apart (0: one cluster).
TrackedPerson Seen(double width, double spacing, double speed) {
  TrackedPerson p;
  p.id = 1;
  p.state = tracking::PersonState::kConfirmed;
  p.updated = true;
  p.vx = speed;
  p.legs_seen = spacing > 0 ? 2 : 1;
  p.leg_width_m = width;
  p.leg_spacing_m = spacing;
  return p;
}

// The stride's spacing swings between 0.2 and 0.6 m over 0.8 s.
double Stride(int scan) { return 0.4 + 0.2 * std::sin(scan * 0.05 * 2 * M_PI / 0.8); }

// Learnt from a stride's phase where the spacing is widest (0.6 m): the
// average must still be the stride's, not that first scan's.
TargetSignature Learnt(double seconds) {
  TargetSignature s;
  for (int i = 0; i * 0.05 < seconds; ++i) s.Learn(Seen(0.11, Stride(i + 4), 0.8), 0.05);
  return s;
}

TEST(PersonLookTest, AveragesEachCueOverItsOwnObservations) {
  PersonLook look(0.25, 1.5);
  for (int i = 0; i < 40; ++i) look.Add(Seen(0.12, Stride(i), 0.8), 0.05);
  EXPECT_NEAR(look.width_m(), 0.12, 1e-9);
  EXPECT_NEAR(look.speed_mps(), 0.8, 1e-9);
  EXPECT_NEAR(look.spacing_m(), 0.4, 0.08) << "a stride's average";
  EXPECT_NEAR(look.width_weight(), 1.25, 1e-9) << "saturates at 5 tau";
  EXPECT_EQ(look.wide_share(), 0.0);
  // A scan that saw none of its legs, or a standing person, adds no gait.
  TrackedPerson hidden = Seen(0.5, 0.3, 0.8);
  hidden.legs_seen = 0;
  look.Add(hidden, 0.05);
  EXPECT_NEAR(look.width_m(), 0.12, 1e-9);
  const double spacing_weight = look.spacing_weight();
  look.Add(Seen(0.12, 0.9, 0.0), 0.05);
  EXPECT_EQ(look.spacing_weight(), spacing_weight);
}

TEST(PersonLookTest, TheWideShareCountsScansWiderThanTheMark) {
  PersonLook look(0.25, 1.5);
  for (int i = 0; i < 40; ++i) look.Add(Seen(i % 4 == 0 ? 0.35 : 0.12, 0.3, 0.8), 0.05, 0.26);
  EXPECT_GT(look.wide_share(), 0.1);
  EXPECT_LT(look.wide_share(), 0.45) << "one scan in four";
  for (int i = 0; i < 10; ++i) look.Add(Seen(0.55, 0, 0.8), 0.05, 0.26);
  EXPECT_GT(look.wide_share(), 0.85) << "half a second of a coat";
}

TEST(TargetSignatureTest, TheLearntSpacingIsTheStridesAverageWhateverItsFirstPhase) {
  const TargetSignature sig = Learnt(2.0);
  EXPECT_NEAR(sig.learned().spacing_m(), 0.4, 0.04);
  EXPECT_GT(sig.learned().spacing_spread_m(), 0.08) << "the stride's swing, not a near-zero start";
}

TEST(TargetSignatureTest, GaitCuesWaitForAStrideOfTheLook) {
  const TargetSignature sig = Learnt(5);
  PersonLook brisk(0.25, 1.5);
  for (int i = 0; i < 10; ++i) brisk.Add(Seen(0.11, Stride(i), 1.4), 0.05, sig.WideAbove());
  EXPECT_NE(sig.Compare(brisk, 0.15, 1.0).cue, "speed") << "0.5 s of it: one phase of a stride";
  for (int i = 10; i < 30; ++i) brisk.Add(Seen(0.11, Stride(i), 1.4), 0.05, sig.WideAbove());
  EXPECT_EQ(sig.Compare(brisk, 0.15, 1.0).cue, "speed");
}

TEST(TargetSignatureTest, StandingWithItsFeetTogetherIsNotWide) {
  const TargetSignature sig = Learnt(5);
  PersonLook standing(0.25, 1.5);
  PersonLook coat(0.25, 1.5);
  for (int i = 0; i < 40; ++i) {
    standing.Add(Seen(0.3, 0, 0.0), 0.05, sig.WideAbove());
    coat.Add(Seen(0.55, 0, 0.0), 0.05, sig.WideAbove());
  }
  EXPECT_EQ(standing.wide_share(), 0.0);
  EXPECT_LT(sig.Compare(standing, 0.15, 1.0).distance, 1.0);
  EXPECT_GT(sig.Compare(coat, 0.15, 1.0).distance, 1.0) << "a coat standing still is still a coat";
}

TEST(TargetSignatureTest, IsReadyAfterTheLearningTime) {
  EXPECT_FALSE(Learnt(1.0).Ready(2.0));
  EXPECT_TRUE(Learnt(2.5).Ready(2.0));
  EXPECT_NEAR(Learnt(3).WideAbove(), 0.11 + 0.15, 1e-9);
}

TEST(TargetSignatureTest, TheTargetFitsAndACoatOrAnotherPaceDoNot) {
  const TargetSignature sig = Learnt(5);
  const double wide = sig.WideAbove();
  PersonLook same(0.25, 1.5), coat(0.25, 1.5), brisk(0.25, 1.5), narrow(0.25, 1.5),
      merged(0.25, 1.5);
  for (int i = 0; i < 40; ++i) {
    same.Add(Seen(0.12, Stride(i + 7), 0.85), 0.05, wide);
    coat.Add(Seen(0.55, 0, 0.8), 0.05, wide);
    brisk.Add(Seen(0.11, Stride(i), 1.4), 0.05, wide);
    narrow.Add(Seen(0.05, Stride(i), 0.8), 0.05, wide);
    // Its two legs in one cluster one scan in five, as when they pass.
    merged.Add(Seen(i % 5 == 0 ? 0.32 : 0.11, Stride(i), 0.8), 0.05, wide);
  }
  const SignatureFit fits = sig.Compare(same, 0.15, 1.0);
  EXPECT_LT(fits.distance, 1.0) << fits.Describe();
  EXPECT_LT(sig.Compare(merged, 0.15, 1.0).distance, 1.0);
  EXPECT_LT(sig.Compare(narrow, 0.15, 1.0).distance, 1.0)
      << "a leg seen edge-on looks narrower, not someone else";
  const SignatureFit c = sig.Compare(coat, 0.15, 1.0, /*width_only=*/true);
  EXPECT_EQ(c.cue, "width");
  EXPECT_GT(c.distance, 1.0);
  const SignatureFit b = sig.Compare(brisk, 0.15, 1.0);
  EXPECT_EQ(b.cue, "speed");
  EXPECT_GT(b.distance, 1.0) << b.Describe();
  EXPECT_LT(sig.Compare(brisk, 0.15, 1.0, /*width_only=*/true).distance, 1.0);
  // Nothing seen of a look: nothing to compare.
  EXPECT_TRUE(sig.Compare(PersonLook(0.25, 1.5), 0.15, 1.0).cue.empty());
}

}  // namespace
}  // namespace legd::following
