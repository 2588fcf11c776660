// legd-eval as a user runs it, on a slice of general_tracking_moving_1 (the
// scans that hold ground truth), checked against the documented result
// within a band: a tracker change that moves the figures a lot must update
// docs/accuracy.md on purpose.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/subprocess.h"

namespace legd::eval {
namespace {

std::string Bag() {
  return legd::testing::DataDir() + "/leg_tracker_benchmarks/general_tracking_moving_1.bag";
}

nlohmann::json RunEval(const std::vector<std::string>& extra, const std::string& dir) {
  std::vector<std::string> argv = {testing::BinaryPath("legd-eval"), "--dataset=bag://" + Bag(),
                                   "--models_dir=" + testing::SourceDir() + "/models", "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = testing::RunCommand(argv, dir, absl::Minutes(5));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(LegdEvalEndToEndTest, SliceOfMoving1WithinTheDocumentedBand) {
  const std::string dir = testing::MakeTempDir();
  // Scans 120..419 hold all of the ground truth (133..404).
  const auto j = RunEval({"--detector=default", "--first_frame=120", "--frames=300"}, dir);
  for (const char* key : {"dataset", "detector", "frames", "gt", "matches", "misses",
                          "false_positives", "id_switches", "mota", "motp_m"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["frames"].get<int>(), 300);
  EXPECT_EQ(j["gt"].get<int>(), 133);  // inside the [-80, 12] degree window
  EXPECT_EQ(j["matches"].get<int>() + j["misses"].get<int>(), 133);
  // Documented in docs/accuracy.md (whole bag); the slice holds every
  // ground-truth scan, so the figures are close to the whole-bag ones.
  // Measured on this slice with the shape-feature model: MOTA 0.459 (70
  // matches, 63 misses, 9 false positives, 0 switches); the band allows
  // small numeric drift only.
  EXPECT_GE(j["mota"].get<double>(), 0.40) << j.dump();
  EXPECT_LE(j["mota"].get<double>(), 0.50) << j.dump();
  EXPECT_GE(j["matches"].get<int>(), 60) << j.dump();
  EXPECT_LE(j["false_positives"].get<int>(), 30) << j.dump();
  EXPECT_LT(j["motp_m"].get<double>(), 0.3);
  std::filesystem::remove_all(dir);
}

// The scoring is said or known, never guessed: the same bag under another
// name is refused until --annotated says who is annotated, and scored
// exactly as the known bag with the benchmark's flags spelled out.
TEST(LegdEvalEndToEndTest, AnUnknownBagNeedsItsScoringSaid) {
  const std::string dir = testing::MakeTempDir();
  const std::string renamed = dir + "/hallway_following.bag";
  std::filesystem::create_symlink(Bag(), renamed);
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv = {testing::BinaryPath("legd-eval"),
                                     "--dataset=bag://" + renamed,
                                     "--models_dir=" + testing::SourceDir() + "/models",
                                     "--json",
                                     "--detector=default",
                                     "--first_frame=120",
                                     "--frames=300"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return testing::RunCommand(argv, dir, absl::Minutes(5));
  };
  auto r = run({});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("--annotated=all"));
  EXPECT_THAT(r.err, ::testing::HasSubstr(renamed));
  r = run({"--annotated=all", "--bearing_window_deg=-80,12"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto said = nlohmann::json::parse(r.out);
  const auto known = RunEval({"--detector=default", "--first_frame=120", "--frames=300"}, dir);
  for (const char* key : {"gt", "matches", "misses", "false_positives", "id_switches", "mota"}) {
    EXPECT_EQ(said[key], known[key]) << key;
  }
  EXPECT_EQ(said["annotated"], "all");
  EXPECT_EQ(said["bearing_window_deg"], nlohmann::json({-80.0, 12.0}));
  EXPECT_EQ(said["scoring_from"], "--annotated, --bearing_window_deg");
  EXPECT_THAT(known["scoring_from"].get<std::string>(),
              ::testing::HasSubstr("general_tracking_moving_1"));
  // Without the window every annotated person in the scan counts; as the
  // target-only protocol, false positives are not counted at all.
  r = run({"--annotated=target"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto target = nlohmann::json::parse(r.out);
  EXPECT_TRUE(target["false_positives"].is_null()) << target.dump();
  EXPECT_TRUE(target["bearing_window_deg"].is_null()) << target.dump();
  EXPECT_GE(target["gt"].get<int>(), said["gt"].get<int>());
  for (const char* bad : {"--annotated=some", "--bearing_window_deg=12,-80"}) {
    r = run({"--annotated=all", bad});
    EXPECT_EQ(r.exit_code, 2) << bad;
  }
  std::filesystem::remove_all(dir);
}

std::string TrainingBag(const std::string& name) {
  return legd::testing::DataDir() + "/leg_tracker/" + name + ".bag";
}

testing::CommandResult RunClusters(const std::vector<std::string>& extra, const std::string& dir) {
  std::vector<std::string> argv = {testing::BinaryPath("legd-eval"),
                                   "--models_dir=" + testing::SourceDir() + "/models"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return testing::RunCommand(argv, dir, absl::Minutes(5));
}

// The classifier alone on leg_tracker's labelled clusters (positive_2: 83
// scans, 116 labelled legs) against the clutter of a people-free bag.
TEST(LegdEvalEndToEndTest, ScoresAClassifierOnLabelledClusters) {
  const std::string dir = testing::MakeTempDir();
  std::map<std::string, nlohmann::json> by_detector;
  for (const std::string detector : {"geometric", "default"}) {
    const auto r = RunClusters({"--clusters=" + TrainingBag("positive_2_extracted"),
                                "--negatives=" + TrainingBag("negative_2"),
                                "--negative_topics=/left_scan", "--detector=" + detector, "--json"},
                               dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr("positive_2_extracted.bag: 83 scans"))
        << "progress per bag";
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key :
         {"auc", "tpr_at_fpr_0.01", "tpr_at_fpr_0.05", "tpr", "fpr", "positives", "negatives"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_GT(j["positives"].get<int>(), 90) << "most of the 116 labels match a cluster";
    EXPECT_LE(j["positives"].get<int>(), 116);
    EXPECT_GT(j["negatives"].get<int>(), 1000);
    for (const char* rate : {"auc", "tpr_at_fpr_0.01", "tpr_at_fpr_0.05", "tpr", "fpr"}) {
      EXPECT_GE(j[rate].get<double>(), 0.0) << rate;
      EXPECT_LE(j[rate].get<double>(), 1.0) << rate;
    }
    EXPECT_LE(j["tpr_at_fpr_0.01"].get<double>(), j["tpr_at_fpr_0.05"].get<double>());
    by_detector[detector] = j;
  }
  // Measured: default AUC 0.894, TPR / FPR at its decision 65.5 / 12.2 %;
  // geometric 0.781, 96.6 / 50.6 % (docs/accuracy.md, near legd-train's
  // leave-one-bag-out figures); the band allows small numeric drift only.
  const auto& d = by_detector["default"];
  EXPECT_GT(d["auc"].get<double>(), 0.85) << d.dump();
  EXPECT_LT(d["auc"].get<double>(), 0.94) << d.dump();
  EXPECT_GT(d["auc"].get<double>(), by_detector["geometric"]["auc"].get<double>());
  EXPECT_LT(d["fpr"].get<double>(), by_detector["geometric"]["fpr"].get<double>());
  EXPECT_EQ(d["positives"].get<int>(), 116);
  EXPECT_EQ(d["negatives"].get<int>(), by_detector["geometric"]["negatives"].get<int>())
      << "the same clusters for every detector";
  std::filesystem::remove_all(dir);
}

TEST(LegdEvalEndToEndTest, ClusterDataWithoutLabelsOrNegativesIsRefused) {
  const std::string dir = testing::MakeTempDir();
  // A people-free bag has no labels.
  auto r = RunClusters({"--clusters=" + TrainingBag("negative_2")}, dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, ::testing::HasSubstr("/training_scan"));
  // The positive bag has no /neg_scan: say which topics were looked at.
  r = RunClusters({"--clusters=" + TrainingBag("positive_2_extracted")}, dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, ::testing::HasSubstr("/neg_scan"));
  r = RunClusters({"--clusters=" + TrainingBag("positive_2_extracted"), "--dataset=bag://" + Bag()},
                  dir);
  EXPECT_EQ(r.exit_code, 2);
  std::filesystem::remove_all(dir);
}

TEST(LegdEvalEndToEndTest, BadArgumentsAreUsageErrors) {
  const std::string dir = testing::MakeTempDir();
  auto r = testing::RunCommand(
      {testing::BinaryPath("legd-eval"), "--dataset=bag://" + Bag(), "--detector=magic"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("--detector"));
  r = testing::RunCommand({testing::BinaryPath("legd-eval"), "--dataset=bag:///no/such.bag",
                           "--models_dir=" + testing::SourceDir() + "/models"},
                          dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, ::testing::HasSubstr("/no/such.bag"));
  std::filesystem::remove_all(dir);
}

// A config's classifier is used as written unless --detector replaces it
// (it used to be replaced by the default model without a word).
TEST(LegdEvalEndToEndTest, TheConfigsClassifierIsHonoured) {
  const std::string dir = testing::MakeTempDir();
  const auto write_config = [&](const std::string& model_path) {
    const std::string path = dir + "/eval.textproto";
    std::ofstream(path) << "perception { classifier { kind: CLASSIFIER_KIND_DWSVDD model_path: \""
                        << model_path << "\" } }\n";
    return path;
  };
  const std::vector<std::string> slice = {"--first_frame=120", "--frames=300"};
  auto with = slice;
  with.push_back("--config=" + write_config(testing::SourceDir() + "/models/dwsvdd.legmodel"));
  const auto from_config = RunEval(with, dir);
  EXPECT_EQ(from_config["detector"].get<std::string>(), "dwsvdd");
  auto flag = slice;
  flag.push_back("--detector=dwsvdd");
  const auto from_flag = RunEval(flag, dir);
  EXPECT_EQ(from_config["mota"].get<double>(), from_flag["mota"].get<double>());
  EXPECT_EQ(from_config["false_positives"].get<int>(), from_flag["false_positives"].get<int>());
  // --detector wins over the config.
  with.push_back("--detector=default");
  EXPECT_EQ(RunEval(with, dir)["detector"].get<std::string>(), "default");
  // A model the config names that is not there is an error, not a fallback.
  const auto r =
      testing::RunCommand({testing::BinaryPath("legd-eval"), "--dataset=bag://" + Bag(),
                           "--config=" + write_config(dir + "/no-such.legmodel"), "--frames=10"},
                          dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, ::testing::HasSubstr("model_path"));
  std::filesystem::remove_all(dir);
}

TEST(LegdEvalEndToEndTest, FollowRunsTheClosedLoopPerSeed) {
  const std::string dir = testing::MakeTempDir();
  const std::string eval = testing::BinaryPath("legd-eval");
  auto r = testing::RunCommand(
      {eval, "--dataset=sim://crossing?duration_s=20", "--follow", "--seeds=1,3-4", "--json"}, dir,
      absl::Minutes(2));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][1]["seed"].get<int>(), 3);
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["scans"].get<int>(), 400);  // 20 s at 20 Hz
    EXPECT_GT(run["locked"].get<int>(), 0) << run.dump();
  }
  // Bad seed lists and a bag with --follow are usage errors.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--dataset=sim://crossing", "--follow", "--seeds=5-1"},
        std::vector<std::string>{"--dataset=sim://crossing", "--follow", "--seeds=a"},
        std::vector<std::string>{"--dataset=bag://" + Bag(), "--follow"}}) {
    std::vector<std::string> argv = {eval, "--models_dir=" + testing::SourceDir() + "/models"};
    argv.insert(argv.end(), bad.begin(), bad.end());
    r = testing::RunCommand(argv, dir);
    EXPECT_EQ(r.exit_code, 2) << bad.back() << ": " << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd::eval
