// On the real leg_tracker bags in ../shared/data (LEGD_DATA_DIR).

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/perception/leg_classifier_factory.h"
#include "tests/testing/subprocess.h"
#include "tools/train/labelled_clusters.h"

namespace legd::train {
namespace {

using legd::testing::DataDir;

v1::PerceptionConfig Perception() {
  v1::DaemonConfig c;
  MaterializeDefaults(&c);
  return c.perception();
}

TEST(RealDataTest, EveryLabelMatchesALegTrackerCluster) {
  int labels = 0, matched = 0, group = 0;
  for (const char* bag : {"positive_1_extracted", "positive_2_extracted", "positive_3_extracted",
                          "positive_4_extracted", "positive_6_extracted", "positive_7_extracted"}) {
    PositiveBagStats st;
    auto got = LoadPositiveBag(DataDir() + "/leg_tracker/" + bag + ".bag", group++, Perception(),
                               0.1, &st);
    ASSERT_TRUE(got.ok()) << got.status();
    labels += st.labels;
    matched += st.matched;
    for (const auto& c : *got) EXPECT_LT(c.range_m, 5.0);
  }
  EXPECT_EQ(labels, 1852);
  EXPECT_EQ(matched, 1852);
}

// legd-train --shadow_filter: the training legs keep their labels and have
// fewer returns beside them (positive_1: flags 0.89 -> 0.99; docs/algorithm.md §1).
TEST(RealDataTest, TheShadowFilterKeepsTheTrainingLegs) {
  const std::string bag = DataDir() + "/leg_tracker/positive_1_extracted.bag";
  const auto mean_flag = [](const std::vector<LabelledCluster>& v) {
    double sum = 0;
    for (const auto& c : v) sum += c.features.occluded_left + c.features.occluded_right;
    return sum / (2.0 * std::max<size_t>(v.size(), 1));
  };
  PositiveBagStats raw_stats, filtered_stats;
  auto raw = LoadPositiveBag(bag, 0, Perception(), 0.1, &raw_stats);
  auto filtered_config = Perception();
  filtered_config.mutable_shadow_filter()->set_enabled(true);
  auto filtered = LoadPositiveBag(bag, 0, filtered_config, 0.1, &filtered_stats);
  ASSERT_TRUE(raw.ok()) << raw.status();
  ASSERT_TRUE(filtered.ok()) << filtered.status();
  EXPECT_EQ(raw_stats.matched, 324);
  EXPECT_GE(filtered_stats.matched, 0.95 * raw_stats.matched);
  EXPECT_GT(mean_flag(*filtered), mean_flag(*raw) + 0.05)
      << mean_flag(*raw) << " without the filter, " << mean_flag(*filtered) << " with it";
}

TEST(RealDataTest, MissingAndCorruptBagsAreErrors) {
  PositiveBagStats st;
  EXPECT_FALSE(LoadPositiveBag("/nonexistent.bag", 0, Perception(), 0.1, &st).ok());
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/junk.bag";
  { std::ofstream(path) << "#ROSBAG V2.0\ngarbage"; }
  EXPECT_FALSE(LoadPositiveBag(path, 0, Perception(), 0.1, &st).ok());
  std::filesystem::remove_all(dir);
}

TEST(RealDataTest, ShippedModelsLoadAsTheirKind) {
  const std::string models = testing::SourceDir() + "/models/";
  const std::pair<const char*, v1::ClassifierKind> kinds[] = {
      {"svdd.legmodel", v1::CLASSIFIER_KIND_SVDD},
      {"dwsvdd.legmodel", v1::CLASSIFIER_KIND_DWSVDD},
      {"default.legmodel", v1::CLASSIFIER_KIND_DEFAULT}};
  for (const auto& [file, kind] : kinds) {
    auto m = model_store::ReadLegModelFile(models + file);
    ASSERT_TRUE(m.ok()) << m.status();
    v1::ClassifierConfig cfg;
    cfg.set_kind(kind);
    cfg.set_score_threshold(0.5);
    EXPECT_TRUE(perception::CreateLegClassifier(cfg, &*m).ok()) << file;
    EXPECT_EQ(m->summary().num_positives(), 1852u) << file;
    // The default model learns the leg's shape, not the laser's sampling.
    EXPECT_EQ(m->feature_set(),
              kind == v1::CLASSIFIER_KIND_DEFAULT ? v1::FEATURE_SET_SHAPE : v1::FEATURE_SET_PAPER)
        << file;
  }
}

// The shipped models are what legd-train makes with the fixed seed: a quick
// run on a subset twice gives byte-identical files.
TEST(RealDataTest, LegdTrainIsReproducible) {
  const std::string dir = testing::MakeTempDir();
  std::string out[2];
  for (int run = 0; run < 2; ++run) {
    const std::string o = dir + "/run" + std::to_string(run);
    std::filesystem::create_directories(o);
    const auto r = testing::RunCommand(
        {testing::BinaryPath("legd-train"), "--data_dir=" + DataDir(), "--output_dir=" + o,
         "--grid=quick", "--positive_bags=positive_2_extracted,positive_3_extracted",
         "--max_negatives=300"},
        dir, absl::Minutes(5));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("| default"), std::string::npos) << r.out;
    out[run] = testing::ReadFile(o + "/default.legmodel");
  }
  EXPECT_FALSE(out[0].empty());
  EXPECT_EQ(out[0], out[1]);
  std::filesystem::remove_all(dir);
}

// legd-train --adapt on a simulated 0.1° laser: the recording labels
// itself, the retrained model is written, loads as a default model, learnt
// from the recording too, and scores its held-out scans better than the
// shipped one (measured 0.90 -> 0.97 AUC on the full set; docs/accuracy.md).
TEST(RealDataTest, LegdTrainAdaptsToANewLaser) {
  const std::string dir = testing::MakeTempDir();
  const std::string model = dir + "/adapted.legmodel";
  const auto r = testing::RunCommand(
      {testing::BinaryPath("legd-train"), "--data_dir=" + DataDir(),
       "--positive_bags=positive_2_extracted,positive_3_extracted",
       "--adapt=sim://messy_indoor?samples_per_scan=3600&duration_s=20", "--adapt_output=" + model},
      dir, absl::Minutes(5));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("legs within 0.40 m of an annotated person"), std::string::npos) << r.out;
  // The held-out rows: "| base | recordings' ... | AUC |" then the adapted one.
  const auto auc_of = [&](const std::string& row_start) {
    const size_t at = r.out.find(row_start);
    if (at == std::string::npos) return -1.0;
    const size_t bar = r.out.find("| ", r.out.find(") |", at) + 1);
    return std::stod(r.out.substr(bar + 2, 5));
  };
  const double before = auc_of("| base | recordings'"), after = auc_of("| adapted | recordings'");
  ASSERT_GT(before, 0) << r.out;
  EXPECT_GT(after, before) << r.out;
  auto m = model_store::ReadLegModelFile(model);
  ASSERT_TRUE(m.ok()) << m.status();
  v1::ClassifierConfig cfg;
  cfg.set_kind(v1::CLASSIFIER_KIND_DEFAULT);
  EXPECT_TRUE(perception::CreateLegClassifier(cfg, &*m).ok());
  EXPECT_GT(m->summary().num_positives(), 425u);       // the two bags' legs and the recording's
  EXPECT_EQ(m->summary().training_files().size(), 4);  // two bags, the negatives, the recording
  std::filesystem::remove_all(dir);
}

TEST(RealDataTest, LegdTrainAdaptRefusesWhatItCannotRead) {
  const std::string dir = testing::MakeTempDir();
  const auto missing = testing::RunCommand(
      {testing::BinaryPath("legd-train"), "--data_dir=" + DataDir(),
       "--positive_bags=positive_2_extracted", "--adapt=bag://" + dir + "/no.bag"},
      dir, absl::Minutes(2));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("no.bag"), std::string::npos) << missing.err;
  const auto share = testing::RunCommand(
      {testing::BinaryPath("legd-train"), "--adapt=sim://messy_indoor", "--adapt_share=0"}, dir,
      absl::Minutes(1));
  EXPECT_EQ(share.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/adapted.legmodel"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd::train

namespace legd::train {
namespace {

// The full run with the default flags writes exactly the shipped models.
TEST(RealDataTest, LegdTrainReproducesTheShippedModels) {
  const std::string dir = testing::MakeTempDir();
  const auto r = testing::RunCommand(
      {testing::BinaryPath("legd-train"), "--data_dir=" + DataDir(), "--output_dir=" + dir}, dir,
      absl::Minutes(15));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* file : {"svdd.legmodel", "dwsvdd.legmodel", "default.legmodel"}) {
    const std::string shipped = testing::ReadFile(testing::SourceDir() + "/models/" + file);
    ASSERT_FALSE(shipped.empty()) << file;
    EXPECT_TRUE(testing::ReadFile(dir + "/" + file) == shipped)
        << file << " differs from models/" << file << ": re-run legd-train and commit";
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd::train
