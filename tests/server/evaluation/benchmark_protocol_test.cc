#include "server/evaluation/benchmark_protocol.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::evaluation {
namespace {

constexpr double kDeg = M_PI / 180.0;

BenchmarkProtocol Resolve(const std::string& path, const ScoringChoice& choice = {},
                          bool refuse = true) {
  auto p = ResolveProtocol(path, "leigh2015", choice, refuse);
  EXPECT_TRUE(p.ok()) << p.status();
  return p.value_or(BenchmarkProtocol{});
}

// The two annotated leg_tracker_benchmarks bags, found by file name in any
// folder, zipped or not, with the scoring their authors' launch files use.
TEST(BenchmarkProtocolTest, TheBenchmarkBagsAreKnownByName) {
  for (const char* path :
       {"/data/leg_tracker_benchmarks/general_tracking_moving_1.bag",
        "general_tracking_moving_1.bag.zip", "bag:///x/general_tracking_moving_1.bag?topic=/scan",
        "/x/general_tracking_moving_1/"}) {
    const BenchmarkProtocol p = Resolve(path);
    EXPECT_EQ(p.annotated, Annotated::kAll) << path;
    ASSERT_TRUE(p.conventions.bearing_window_rad.has_value()) << path;
    EXPECT_NEAR(p.conventions.bearing_window_rad->first, -80 * kDeg, 1e-12);
    EXPECT_NEAR(p.conventions.bearing_window_rad->second, 12 * kDeg, 1e-12);
    EXPECT_NE(p.chosen_by.find("general_tracking_moving_1"), std::string::npos) << p.chosen_by;
  }
  const BenchmarkProtocol f = Resolve("/data/person_following_outdoor_1.bag");
  EXPECT_EQ(f.annotated, Annotated::kTarget);
  EXPECT_TRUE(f.ignore_false_positives());
  EXPECT_FALSE(f.conventions.bearing_window_rad.has_value());
}

// A name that merely contains the words is not the benchmark: it used to
// be scored without false positives for holding "following".
TEST(BenchmarkProtocolTest, AnUnknownBagIsRefusedWithoutAChoice) {
  for (const char* path :
       {"/data/my_following_run.bag", "/data/general_tracking_moving_2.bag", "hallway.bag"}) {
    auto p = ResolveProtocol(path, "leigh2015", {}, /*refuse_unknown=*/true);
    ASSERT_FALSE(p.ok()) << path;
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(p.status().message().find("--annotated=all"), std::string::npos) << p.status();
    EXPECT_NE(p.status().message().find(path), std::string::npos) << p.status();
  }
  // The daemon's counters count wherever ground truth comes.
  const BenchmarkProtocol d = Resolve("/data/my_following_run.bag", {}, /*refuse=*/false);
  EXPECT_EQ(d.annotated, Annotated::kAll);
  EXPECT_NE(d.chosen_by.find("assumed"), std::string::npos);
}

TEST(BenchmarkProtocolTest, ChoicesWinOverWhatIsKnown) {
  ScoringChoice c;
  c.annotated = Annotated::kTarget;
  BenchmarkProtocol p = Resolve("hallway.bag", c);
  EXPECT_TRUE(p.ignore_false_positives());
  EXPECT_FALSE(p.conventions.bearing_window_rad.has_value()) << "no window unless one is given";
  c.bearing_window_deg = std::make_pair(-30.0, 45.0);
  p = Resolve("general_tracking_moving_1.bag", c);
  EXPECT_EQ(p.annotated, Annotated::kTarget);
  ASSERT_TRUE(p.conventions.bearing_window_rad.has_value());
  EXPECT_NEAR(p.conventions.bearing_window_rad->first, -30 * kDeg, 1e-12);
  EXPECT_NEAR(p.conventions.bearing_window_rad->second, 45 * kDeg, 1e-12);
  // Only the window given: who is annotated still comes from the bag.
  ScoringChoice w;
  w.bearing_window_deg = std::make_pair(-10.0, 10.0);
  p = Resolve("person_following_outdoor_1.bag", w);
  EXPECT_EQ(p.annotated, Annotated::kTarget);
  EXPECT_NEAR(p.conventions.bearing_window_rad->second, 10 * kDeg, 1e-12);
  EXPECT_FALSE(ResolveProtocol("hallway.bag", "leigh2015", w, true).ok())
      << "a window says nothing of who";
}

TEST(BenchmarkProtocolTest, SimulatedDatasetsAnnotateEveryone) {
  const BenchmarkProtocol p = Resolve("sim://crossing?seed=3");
  EXPECT_EQ(p.annotated, Annotated::kAll);
  EXPECT_FALSE(p.conventions.bearing_window_rad.has_value());
}

TEST(BenchmarkProtocolTest, ProtocolsAndFlagTexts) {
  EXPECT_DOUBLE_EQ(Resolve("sim://x").conventions.threshold, 0.75);
  EXPECT_TRUE(ResolveProtocol("sim://x", "pymotmetrics", {}, true).ok());
  EXPECT_FALSE(ResolveProtocol("sim://x", "clearmot", {}, true).ok());
  EXPECT_EQ(*ParseAnnotated("all"), Annotated::kAll);
  EXPECT_EQ(*ParseAnnotated("target"), Annotated::kTarget);
  EXPECT_FALSE(ParseAnnotated("everyone").ok());
  const auto w = ParseBearingWindowDeg("-80,12");
  ASSERT_TRUE(w.ok()) << w.status();
  EXPECT_DOUBLE_EQ(w->first, -80);
  EXPECT_DOUBLE_EQ(w->second, 12);
  for (const char* bad : {"", "-80", "12,-80", "5,5", "-200,0", "0,181", "a,b", "1,2,3", "nan,1"}) {
    EXPECT_FALSE(ParseBearingWindowDeg(bad).ok()) << bad;
  }
}

}  // namespace
}  // namespace legd::evaluation
