// Per-scan cost of the people tracker on a walking crowd: 10 people and 30
// clutter objects in a room seen by a 3 600-beam 360-degree LiDAR at 20 Hz
// (bench/synthetic_scan.h), detected by the shipped default classifier as the
// daemon does. Only PeopleTracker::Update is timed; the sequence (20 s) is
// detected once up front and replayed, with a fresh tracker each time round.

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench/bench_models.h"
#include "bench/synthetic_scan.h"
#include "proto/config_rules.h"
#include "server/perception/leg_detector.h"
#include "server/tracking/people_tracker.h"

namespace {

using legd::LaserScan;
using legd::tracking::LegDetection;

struct Frame {
  LaserScan scan;
  std::vector<LegDetection> detections;
};

// A scan's detections, as PerceptionPipeline hands them on.
std::vector<LegDetection> DetectionsOf(const LaserScan& scan) {
  static const auto perception = legd::bench::DefaultPerception();
  const auto& classifier = *legd::bench::ShippedClassifiers().back().second;  // default
  std::vector<LegDetection> out;
  for (const auto& c :
       legd::perception::DetectLegClusters(scan, perception.segmentation(), classifier,
                                           perception.classifier().max_candidate_width_m())) {
    LegDetection d{c.cluster.mean_x, c.cluster.mean_y, c.score.score, {}, c.features.width_m};
    for (const auto& p : c.cluster.points) d.beams.push_back(p.beam);
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<Frame> Detect(std::vector<LaserScan> scans) {
  std::vector<Frame> frames;
  for (auto& scan : scans) {
    Frame f;
    f.detections = DetectionsOf(scan);
    f.scan = std::move(scan);
    frames.push_back(std::move(f));
  }
  return frames;
}

// A tracker fed a recorded sequence over and over: back at the start, a
// fresh tracker takes over, outside the timing.
class ReplayedTracker {
 public:
  explicit ReplayedTracker(size_t frames) : frames_(frames) {
    legd::MaterializeDefaults(&config_);
    tracker_ = std::make_unique<legd::tracking::PeopleTracker>(config_);
  }
  // The index of the frame to feed next.
  size_t Next(benchmark::State& state) {
    if (next_ == frames_) {
      state.PauseTiming();
      tracker_ = std::make_unique<legd::tracking::PeopleTracker>(config_);
      next_ = 0;
      state.ResumeTiming();
    }
    return next_++;
  }
  legd::tracking::PeopleTracker& tracker() { return *tracker_; }

 private:
  size_t frames_, next_ = 0;
  legd::v1::TrackerConfig config_;
  std::unique_ptr<legd::tracking::PeopleTracker> tracker_;
};

void BM_Tracker_Crowd(benchmark::State& state) {
  const int people = static_cast<int>(state.range(0));
  const auto frames = Detect(legd::bench::SyntheticCrowdSequence(3600, people, 30, 400, 7));
  ReplayedTracker replay(frames.size());
  size_t reported = 0;
  for (auto _ : state) {
    const Frame& f = frames[replay.Next(state)];
    auto out = replay.tracker().Update(f.scan.acquisition_time, f.scan, f.detections, std::nullopt);
    reported += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["people_reported"] =
      benchmark::Counter(static_cast<double>(reported) / state.iterations());
  state.counters["detections"] = static_cast<double>(frames[frames.size() / 2].detections.size());
}

// Growth with the people in view: detection and tracking of each scan of
// the crowd at Arg people (docs/performance-growth.png).
void BM_Pipeline_People(benchmark::State& state) {
  const auto scans =
      legd::bench::SyntheticCrowdSequence(3600, static_cast<int>(state.range(0)), 30, 200, 7);
  ReplayedTracker replay(scans.size());
  for (auto _ : state) {
    const LaserScan& scan = scans[replay.Next(state)];
    auto out =
        replay.tracker().Update(scan.acquisition_time, scan, DetectionsOf(scan), std::nullopt);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["people"] = static_cast<double>(state.range(0));
}

// Arg = people walking (with 30 clutter objects).
BENCHMARK(BM_Tracker_Crowd)->Arg(0)->Arg(10)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pipeline_People)
    ->Arg(0)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Arg(30)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
