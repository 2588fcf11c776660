// A recording labels itself: legs of the people the tracker sees walk,
// clutter on what stays occupied. Scored on the simulation's ground truth,
// which the labelling never reads.

#include "tools/train/self_labeller.h"

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "sim/lidar_simulator.h"
#include "sim/scenario_loader.h"
#include "sim/sim_session.h"
#include "tools/train/scan_odometry.h"

namespace legd::train {
namespace {

// The scenario's scans, its robot standing or (`drive`) going back and
// forth at 0.3 m/s, turning a little.
std::vector<ScanFrame> Simulate(const std::string& scenario_name, uint32_t seed, double seconds,
                                bool drive = false) {
  auto scenario = sim::LoadScenario(scenario_name);
  EXPECT_TRUE(scenario.ok()) << scenario.status();
  sim::SimSession session(*scenario, seed);
  std::vector<ScanFrame> frames;
  for (int i = 0; i < static_cast<int>(seconds / session.scan_period_s()); ++i) {
    const double v = (i / 100) % 2 == 0 ? 0.3 : -0.3;
    if (drive) session.world().SetWheelSpeeds(v, v + 0.03);
    const sim::SimScan s = session.Next();
    ScanFrame f;
    f.scan = sim::ToLaserScan(s, i, scenario->lidar().max_range_m());
    f.sensor_pose = s.robot;
    f.ground_truth = s.ground_truth;
    f.annotated = true;
    frames.push_back(std::move(f));
  }
  return frames;
}

absl::StatusOr<SelfLabels> Label(const std::vector<ScanFrame>& frames,
                                 const SelfLabelOptions& options = {}) {
  v1::DaemonConfig c;
  MaterializeDefaults(&c);
  auto classifier = model_store::LoadLegClassifier(c.perception().classifier());
  if (!classifier.ok()) return classifier.status();
  return SelfLabel(frames, c.perception(), c.tracker(), std::move(*classifier), options);
}

// Enough labels of each kind, and (against the truth) at most the given
// shares wrong: legs away from everyone, clutter near someone.
void ExpectMostlyRight(const SelfLabelStats& st, int min_positives, double wrong_positives,
                       double wrong_negatives) {
  EXPECT_GT(st.positives, min_positives);
  EXPECT_GT(st.negatives, 500);
  ASSERT_TRUE(st.annotated);
  EXPECT_GE(st.positives_near_truth, (1 - wrong_positives) * st.positives);
  EXPECT_LE(st.negatives_near_truth, wrong_negatives * st.negatives);
}

TEST(SelfLabellerTest, WalkersLegsArePositivesAndFurnitureIsClutter) {
  const auto frames = Simulate("messy_indoor", 2, 30);
  auto got = Label(frames);
  ASSERT_TRUE(got.ok()) << got.status();
  const auto& st = got->stats;
  EXPECT_EQ(st.scans, static_cast<int>(frames.size()));
  EXPECT_GE(st.walkers, 2);
  EXPECT_LE(st.walkers, st.people);
  ExpectMostlyRight(st, 1000, 0.03, 0.02);
  // The last 30 % of the scans are held out, each cluster once.
  EXPECT_EQ(got->positives.size() + got->held_out_positives.size(),
            static_cast<size_t>(st.positives));
  EXPECT_EQ(got->negatives.size() + got->held_out_negatives.size(),
            static_cast<size_t>(st.negatives));
  EXPECT_GT(got->held_out_positives.size(), 0.15 * st.positives);
  EXPECT_LT(got->held_out_positives.size(), 0.45 * st.positives);
  for (const auto& c : got->positives) {
    EXPECT_TRUE(c.is_leg);
    EXPECT_EQ(c.group, 1000);
    EXPECT_GT(c.features.num_points, 0);
  }
  for (const auto& c : got->negatives) EXPECT_FALSE(c.is_leg);
}

TEST(SelfLabellerTest, TheLabelsNeverReadTheGroundTruth) {
  auto frames = Simulate("messy_indoor", 2, 10);
  auto with = Label(frames);
  for (auto& f : frames) {
    f.ground_truth.clear();
    f.annotated = false;
  }
  auto without = Label(frames);
  ASSERT_TRUE(with.ok() && without.ok());
  EXPECT_EQ(with->stats.positives, without->stats.positives);
  EXPECT_EQ(with->stats.negatives, without->stats.negatives);
  EXPECT_FALSE(without->stats.annotated);
}

TEST(SelfLabellerTest, NoWalkerNoLegs) {
  // Demanding more travel than anyone in 10 s makes: clutter only.
  SelfLabelOptions o;
  o.min_travel_m = 50;
  auto got = Label(Simulate("messy_indoor", 2, 10), o);
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_EQ(got->stats.walkers, 0);
  EXPECT_EQ(got->stats.positives, 0);
  EXPECT_GT(got->stats.negatives, 0);
}

TEST(SelfLabellerTest, AMovingRobotsScansPlacedByScanOdometryLabelAsWell) {
  // What legd-train does for a recording without odometry.
  auto frames = Simulate("messy_indoor", 2, 30, /*drive=*/true);
  ScanOdometry odometry;
  for (auto& f : frames) f.sensor_pose = odometry.Add(f.scan);
  EXPECT_EQ(odometry.failed_matches(), 0);
  auto got = Label(frames);
  ASSERT_TRUE(got.ok()) << got.status();
  ExpectMostlyRight(got->stats, 1000, 0.03, 0.02);
}

TEST(SelfLabellerTest, WithoutAFixedFrameTheTrackerAloneLabels) {
  // No poses and no map: long-tracked people's legs, and clusters away from
  // everyone tracked. Fewer and weaker labels, still mostly right here.
  auto frames = Simulate("messy_indoor", 2, 30);
  for (auto& f : frames) f.sensor_pose.reset();
  SelfLabelOptions o;
  o.fixed_frame = false;
  auto got = Label(frames, o);
  ASSERT_TRUE(got.ok()) << got.status();
  ExpectMostlyRight(got->stats, 500, 0.1, 0.05);
}

TEST(SelfLabellerTest, RefusesWhatCannotBeLabelled) {
  EXPECT_EQ(Label({}).status().code(), absl::StatusCode::kInvalidArgument);
  SelfLabelOptions o;
  o.holdout_share = 1;
  EXPECT_EQ(Label(Simulate("messy_indoor", 1, 1), o).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace legd::train
