// legd-bench: per-scan cost of the perception core (segmentation + features +
// classification) on real and synthetic scans. Run from the source root, or
// set LEGD_DATA_DIR and LEGD_MODELS_DIR.
//   build/bin/legd-bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <iostream>
#include <string>
#include <vector>

#include "bench/bench_models.h"
#include "bench/synthetic_scan.h"
#include "drivers/bag/bag_reader.h"
#include "legd/v1/config.pb.h"
#include "server/perception/leg_detector.h"
#include "server/perception/scan_segmenter.h"

namespace {

using legd::LaserScan;

using legd::bench::EnvOr;

legd::v1::PerceptionConfig Defaults() { return legd::bench::DefaultPerception(); }

const legd::perception::LegClassifierInterface& Classifier(int index) {
  return *legd::bench::ShippedClassifiers().at(index).second;
}
const std::string& ClassifierName(int index) {
  return legd::bench::ShippedClassifiers().at(index).first;
}

const std::vector<LaserScan>& LegTrackerScans() {
  static std::vector<LaserScan>* scans = [] {
    auto* out = new std::vector<LaserScan>();
    const std::string path = EnvOr("LEGD_DATA_DIR", "../shared/data") +
                             "/leg_tracker_benchmarks/general_tracking_moving_1.bag";
    legd::bag::BagVisitor v;
    v.on_scan = [&](const std::string&, absl::Time, const std::string&, LaserScan s) {
      out->push_back(std::move(s));
    };
    if (auto s = legd::bag::ReadBag(path, {"/scan"}, v); !s.ok() || out->empty()) {
      std::cerr << "legd-bench: " << s.message() << " (set LEGD_DATA_DIR)\n";
      std::exit(1);
    }
    return out;
  }();
  return *scans;
}

// Detection of `scans` in turn with classifier `index` (geometric, svdd,
// dwsvdd, default).
void RunPerception(benchmark::State& state, const std::vector<LaserScan>& scans, int index) {
  const auto& clf = Classifier(index);
  const auto seg = Defaults().segmentation();
  const double gate = Defaults().classifier().max_candidate_width_m();
  size_t i = 0, clusters = 0;
  for (auto _ : state) {
    auto out = legd::perception::DetectLegClusters(scans[i], seg, clf, gate);
    clusters += out.size();
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % scans.size();
  }
  state.SetLabel(ClassifierName(index));
  state.counters["clusters_per_scan"] =
      benchmark::Counter(static_cast<double>(clusters) / state.iterations());
  state.counters["beams"] = static_cast<double>(scans[0].ranges_m.size());
}

std::vector<LaserScan> Synthetic(int samples) {
  std::vector<LaserScan> out;
  for (uint64_t seed = 1; seed <= 32; ++seed)
    out.push_back(legd::bench::SyntheticR2000Scan(samples, seed));
  return out;
}

void BM_Perception_LegTracker768(benchmark::State& state) {
  RunPerception(state, LegTrackerScans(), state.range(0));
}
void BM_Perception_R2000_3600(benchmark::State& state) {
  static const auto scans = Synthetic(3600);
  RunPerception(state, scans, state.range(0));
}
void BM_Perception_R2000_8400(benchmark::State& state) {
  static const auto scans = Synthetic(8400);
  RunPerception(state, scans, state.range(0));
}

// Growth with the beam count: the default detector on the synthetic room at
// Arg beams (docs/performance-growth.png).
void BM_Perception_Beams(benchmark::State& state) {
  std::vector<LaserScan> scans;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    scans.push_back(legd::bench::SyntheticR2000Scan(static_cast<int>(state.range(0)), seed));
  }
  RunPerception(state, scans, 3);
}

// Stage by stage on the synthetic 3600-beam scans: where the time goes.
void BM_Stage_Segment_R2000_3600(benchmark::State& state) {
  static const auto scans = Synthetic(3600);
  const auto seg = Defaults().segmentation();
  size_t i = 0;
  for (auto _ : state) {
    auto c = legd::perception::SegmentScan(scans[i], seg);
    benchmark::DoNotOptimize(c.data());
    i = (i + 1) % scans.size();
  }
}
void BM_Stage_Features_R2000_3600(benchmark::State& state) {
  static const auto scans = Synthetic(3600);
  static const auto clusters = [] {
    std::vector<std::vector<legd::perception::PointCluster>> out;
    for (const auto& s : scans)
      out.push_back(legd::perception::SegmentScan(s, Defaults().segmentation()));
    return out;
  }();
  size_t i = 0;
  for (auto _ : state) {
    for (const auto& c : clusters[i]) {
      auto f = legd::perception::ComputeFeatures(c, scans[i]);
      benchmark::DoNotOptimize(f);
    }
    i = (i + 1) % scans.size();
  }
}
// One Classify call on a typical leg's features.
void BM_Stage_ClassifyOne(benchmark::State& state) {
  const auto& clf = Classifier(state.range(0));
  legd::perception::ClusterFeatures f;
  f.num_points = 8;
  f.girth_m = 0.18;
  f.width_m = 0.11;
  f.distance_m = 1.5;
  f.mean_spacing_m = 0.02;
  f.spacing_ratio = 2;
  // The shape features of the same leg (the default model reads these).
  f.shape_points = 6;
  f.shape_girth_m = 0.15;
  f.shape_std_m = 0.04;
  f.shape_linearity_m = 0.02;
  f.shape_circularity_m = 0.002;
  f.shape_radius_m = 0.06;
  f.shape_iav_rad = 2.2;
  f.shape_iav_std_rad = 0.2;
  f.shape_bulge = 0.4;
  f.shape_spacing_ratio = 1.3;
  for (auto _ : state) {
    auto s = clf.Classify(f);
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(ClassifierName(state.range(0)));
}
BENCHMARK(BM_Stage_ClassifyOne)->DenseRange(0, 3);
BENCHMARK(BM_Stage_Segment_R2000_3600)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stage_Features_R2000_3600)->Unit(benchmark::kMicrosecond);

// Arg = classifier: 0 geometric, 1 svdd, 2 dwsvdd, 3 default.
BENCHMARK(BM_Perception_LegTracker768)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Perception_R2000_3600)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Perception_R2000_8400)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Perception_Beams)
    ->Arg(768)
    ->Arg(1440)
    ->Arg(3600)
    ->Arg(8400)
    ->Arg(16800)
    ->Arg(25200)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
