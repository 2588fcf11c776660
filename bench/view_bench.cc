// legd-bench: the live view's frame for one R2000 scan (3 600 beams) with
// its clusters and ten people: built from the streams' messages (on the
// scan thread) and printed as proto JSON (on the web server's encoder
// thread, once per frame whoever watches).

#include <benchmark/benchmark.h>

#include "bench/bench_models.h"
#include "bench/synthetic_scan.h"
#include "proto/config_rules.h"
#include "server/perception/leg_detector.h"
#include "server/web/view_frame.h"

namespace {

// The inputs of one frame; the scan, clusters and people it points to live
// as long as the process.
const legd::web::ViewInputs& R2000Inputs() {
  static const legd::web::ViewInputs* in = [] {
    auto* scan = new legd::LaserScan(legd::bench::SyntheticR2000Scan(3600, 1));
    const legd::v1::PerceptionConfig perception = legd::bench::DefaultPerception();
    auto* out = new legd::pipeline::PipelineOutput();
    out->clusters = legd::perception::DetectLegClusters(
        *scan, perception.segmentation(), *legd::bench::ShippedClassifiers().back().second,
        perception.classifier().max_candidate_width_m());
    for (int i = 0; i < 10; ++i) {
      legd::tracking::TrackedPerson& p = out->people.emplace_back();
      p.id = 100 + i;
      p.sensor_x = 1 + 0.5 * i;
      p.sensor_y = 0.3 * i;
    }
    auto* v = new legd::web::ViewInputs();
    v->scan = scan;
    v->out = out;
    v->sensor_pose = legd::Rigid2{1, 2, 0.3};
    return v;
  }();
  return *in;
}

const legd::v1::DaemonConfig& Config() {
  static const legd::v1::DaemonConfig* config = [] {
    auto* c = new legd::v1::DaemonConfig();
    legd::MaterializeDefaults(c);
    return c;
  }();
  return *config;
}

void BM_ViewFrameBuild_R2000_3600(benchmark::State& state) {
  const legd::rpc::FrameTransform frames(Config().robot());
  for (auto _ : state) {
    legd::v1::ViewFrame f = legd::web::BuildViewFrame(R2000Inputs(), frames, Config().following());
    benchmark::DoNotOptimize(&f);
  }
  state.counters["clusters"] = static_cast<double>(R2000Inputs().out->clusters.size());
}

void BM_ViewFrameJson_R2000_3600(benchmark::State& state) {
  const legd::v1::ViewFrame f = legd::web::BuildViewFrame(
      R2000Inputs(), legd::rpc::FrameTransform(Config().robot()), Config().following());
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string json = legd::web::ViewFrameJson(f);
    bytes = json.size();
    benchmark::DoNotOptimize(json.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

}  // namespace

BENCHMARK(BM_ViewFrameBuild_R2000_3600)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ViewFrameJson_R2000_3600)->Unit(benchmark::kMicrosecond);
