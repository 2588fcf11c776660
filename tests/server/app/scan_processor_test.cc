#include "server/app/scan_processor.h"

#include <cmath>
#include <sstream>

#include "gtest/gtest.h"
#include "prometheus/text_serializer.h"
#include "proto/config_rules.h"
#include "server/metrics/prometheus/prometheus_registry.h"
#include "sim/sim_uri.h"
#include "tests/testing/metrics_text.h"
#include "tools/eval/sim_dataset.h"

namespace legd {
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
  auto uri = sim::LoadSimUri("sim://messy_indoor?seed=3&duration_seconds=8");
  EXPECT_TRUE(uri.ok()) << uri.status();
  drivers::AnnotatedDataset ds = eval::SimulateDataset(*uri);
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
  for (const char* name : {"legd_mot_ground_truth_total", "legd_mot_matches_total", "legd_mot_misses_total",
                           "legd_mot_false_positives_total", "legd_mot_id_switches_total"}) {
    ASSERT_EQ(r.metrics.count(name), 1u) << name << " is exported (dashboards expect the series)";
    EXPECT_EQ(r.metrics.at(name), 0) << name;
  }
  EXPECT_TRUE(std::isnan(r.mota));
  EXPECT_EQ(r.metrics.at("legd_scans_total"), static_cast<double>(r.scans)) << "every scan still processed";
}

}  // namespace
}  // namespace legd
