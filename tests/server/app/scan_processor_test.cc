#include "server/app/scan_processor.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "prometheus/text_serializer.h"
#include "proto/config_rules.h"
#include "server/metrics/prometheus/prometheus_registry.h"
#include "server/model_store/model_file.h"
#include "sim/sim_uri.h"
#include "tests/testing/metrics_text.h"
#include "tests/testing/subprocess.h"
#include "tools/eval/sim_dataset.h"

namespace legd::app {
namespace {

struct Processed {
  std::map<std::string, double> metrics;
  double mota = 0;
  size_t people_seen = 0;  // summed over scans
  size_t scans = 0;
};

// Eight seconds of the messy room through a ScanProcessor, with the frames
// as the simulation annotates them or stripped to what a live sensor gives.
Processed Process(bool as_live_sensor) {
  auto uri = sim::LoadSimUri("sim://messy_indoor?seed=3&duration_s=8");
  EXPECT_TRUE(uri.ok()) << uri.status();
  bag::AnnotatedDataset ds = eval::SimulateDataset(*uri);
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  metrics::PrometheusRegistry registry;
  auto p = ScanProcessor::Create(config, "messy_indoor", &registry);
  EXPECT_TRUE(p.ok()) << p.status();
  Processed run;
  run.scans = ds.frames.size();
  for (size_t k = 0; k < ds.frames.size(); ++k) {
    ScanFrame f = ds.frames[k];
    if (as_live_sensor) {
      f.ground_truth.clear();
      f.annotated = false;
    }
    run.people_seen += (*p)->Process(f, k).people.size();
  }
  std::ostringstream text;
  prometheus::TextSerializer().Serialize(text, registry.collectable()->Collect());
  run.metrics = testing::ParseMetrics(text.str());
  run.mota = (*p)->mota();
  return run;
}

TEST(ScanProcessorTest, CountsClearMotOnAnAnnotatedSource) {
  const Processed r = Process(false);
  EXPECT_GT(r.metrics.at("legd_mot_ground_truth_total"), 100);
  EXPECT_GT(r.metrics.at("legd_mot_matches_total"), 50);
  EXPECT_FALSE(std::isnan(r.mota));
}

// A live sensor has no ground truth: its tracks are nobody's false positives,
// and a dashboard's MOTA must not show them as errors (before, every track of
// a real R2000 counted as one).
TEST(ScanProcessorTest, CountsNothingWithoutGroundTruth) {
  const Processed r = Process(true);
  EXPECT_GT(r.people_seen, 50u) << "there were tracks to miscount";
  for (const char* name :
       {"legd_mot_ground_truth_total", "legd_mot_matches_total", "legd_mot_misses_total",
        "legd_mot_false_positives_total", "legd_mot_id_switches_total"}) {
    ASSERT_EQ(r.metrics.count(name), 1u) << name << " is exported (dashboards expect the series)";
    EXPECT_EQ(r.metrics.at(name), 0) << name;
  }
  EXPECT_TRUE(std::isnan(r.mota));
  EXPECT_EQ(r.metrics.at("legd_scans_total"), static_cast<double>(r.scans))
      << "every scan still processed";
}

// Classified legs in two seconds of the messy room from `first`.
int LegsIn(ScanProcessor* p, const bag::AnnotatedDataset& ds, size_t first) {
  int legs = 0;
  for (size_t k = first; k < first + 40 && k < ds.frames.size(); ++k) {
    for (const auto& c : p->Process(ds.frames[k], k).clusters) legs += c.score.is_leg;
  }
  return legs;
}

// `seconds` of the messy room and a processor with the default config.
struct Room {
  explicit Room(double seconds) {
    auto uri = sim::LoadSimUri(absl::StrCat("sim://messy_indoor?seed=3&duration_s=", seconds));
    EXPECT_TRUE(uri.ok()) << uri.status();
    ds = eval::SimulateDataset(*uri);
    v1::DaemonConfig config;
    MaterializeDefaults(&config);
    auto created = ScanProcessor::Create(config, "", &registry);
    EXPECT_TRUE(created.ok()) << created.status();
    processor = std::move(*created);
  }
  bag::AnnotatedDataset ds;
  metrics::PrometheusRegistry registry;
  std::unique_ptr<ScanProcessor> processor;
};

// Daemon.ReloadModel's work: the model swapped between scans, the tracks
// kept; what does not load refused with its reading's code and the running
// model kept.
TEST(ScanProcessorTest, ReloadModelSwapsBetweenScansAndRefusesWhatDoesNotLoad) {
  Room room(8);
  const auto& ds = room.ds;
  auto& registry = room.registry;
  ScanProcessor* const p = room.processor.get();
  EXPECT_EQ(p->model(), "built-in");
  ASSERT_GT(LegsIn(p, ds, 0), 20);

  // A default model that takes nothing for a leg (its sphere shrunk away).
  const std::string dir = testing::MakeTempDir();
  auto blind = model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT);
  ASSERT_TRUE(blind.ok());
  blind->set_r_squared(-1e6);
  ASSERT_TRUE(model_store::WriteLegModelFile(dir + "/site.legmodel", *blind).ok());
  ASSERT_TRUE(p->ReloadModel(dir + "/site.legmodel").ok());
  EXPECT_EQ(p->model(), dir + "/site.legmodel");
  EXPECT_EQ(LegsIn(p, ds, 40), 0);

  // Refused: the running model stays.
  EXPECT_EQ(p->ReloadModel(dir + "/none.legmodel").code(), absl::StatusCode::kNotFound);
  std::ofstream(dir + "/junk.legmodel") << "not a model";
  EXPECT_FALSE(p->ReloadModel(dir + "/junk.legmodel").ok());
  auto dwsvdd = model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DWSVDD);
  ASSERT_TRUE(dwsvdd.ok());
  ASSERT_TRUE(model_store::WriteLegModelFile(dir + "/dwsvdd.legmodel", *dwsvdd).ok());
  const absl::Status other_kind = p->ReloadModel(dir + "/dwsvdd.legmodel");
  EXPECT_EQ(other_kind.code(), absl::StatusCode::kInvalidArgument) << other_kind;
  EXPECT_EQ(p->model(), dir + "/site.legmodel");
  EXPECT_EQ(LegsIn(p, ds, 80), 0);

  // An empty path reads the running model's file again.
  auto good = model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT);
  ASSERT_TRUE(model_store::WriteLegModelFile(dir + "/site.legmodel", *good).ok());
  ASSERT_TRUE(p->ReloadModel("").ok());
  EXPECT_GT(LegsIn(p, ds, 120), 20);

  std::ostringstream text;
  prometheus::TextSerializer().Serialize(text, registry.collectable()->Collect());
  const auto m = testing::ParseMetrics(text.str());
  EXPECT_EQ(m.at("legd_model_reloads_total{result=\"ok\"}"), 2);
  EXPECT_EQ(m.at("legd_model_reloads_total{result=\"refused\"}"), 3);
  std::filesystem::remove_all(dir);
}

// Reloads from another thread while scans run (the TSan pass checks the
// locking): every scan runs one whole model, and the last reload's name is
// the one reported.
TEST(ScanProcessorTest, ReloadsFromAnotherThreadWhileScansRun) {
  Room room(4);
  const auto& ds = room.ds;
  ScanProcessor* const p = room.processor.get();
  const std::string dir = testing::MakeTempDir();
  const std::string a = dir + "/a.legmodel", b = dir + "/b.legmodel";
  ASSERT_TRUE(
      model_store::WriteLegModelFile(a, *model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT))
          .ok());
  ASSERT_TRUE(
      model_store::WriteLegModelFile(b, *model_store::BuiltInLegModel(v1::CLASSIFIER_KIND_DEFAULT))
          .ok());
  std::thread reloader([&] {
    for (int i = 0; i < 20; ++i) EXPECT_TRUE(p->ReloadModel(i % 2 == 0 ? a : b).ok());
  });
  size_t people = 0;
  for (size_t k = 0; k < ds.frames.size(); ++k) people += p->Process(ds.frames[k], k).people.size();
  reloader.join();
  EXPECT_GT(people, 0u);
  EXPECT_EQ(p->model(), b);
  std::filesystem::remove_all(dir);
}

TEST(ScanProcessorTest, TheGeometricClassifierHasNoModelToReload) {
  v1::DaemonConfig config;
  config.mutable_perception()->mutable_classifier()->set_kind(v1::CLASSIFIER_KIND_GEOMETRIC);
  MaterializeDefaults(&config);
  metrics::PrometheusRegistry registry;
  auto p = ScanProcessor::Create(config, "", &registry);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ((*p)->ReloadModel("/models/default.legmodel").code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ((*p)->model(), "rules");
}

}  // namespace
}  // namespace legd::app
