// The perception pipeline's outputs stay what they were: every cluster's
// size and score and every reported track, scan by scan, on the two real
// benchmark bags and on synthetic 3 600- and 8 400-beam R2000 scenes, against
// the figures the build before a change recorded (golden/*.txt). Speed work
// must keep them (docs/performance.md). A deliberate change of the outputs
// records new figures with
//
//   LEGD_UPDATE_GOLDEN=1 build/tests/pipeline_golden_test
//
// and says why in its commit. Numbers compare within 1e-6 (scores) and
// 1e-5 m (positions), so the sanitizer builds' code generation passes too.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "bench/synthetic_scan.h"
#include "drivers/bag/annotated_bag.h"
#include "gtest/gtest.h"
#include "legd/v1/config.pb.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/pipeline/perception_pipeline.h"
#include "tests/testing/subprocess.h"

namespace legd::pipeline {
namespace {

using legd::testing::DataDir;

std::string GoldenPath(const std::string& name) {
  return testing::SourceDir() + "/tests/server/pipeline/golden/" + name + ".txt";
}

// One line per scan: "clusters: POINTS:SCORE ... | tracks: ID:X:Y ...".
std::string Line(const PipelineOutput& out) {
  std::string l = "c";
  for (const auto& c : out.clusters) {
    absl::StrAppend(&l, " ", c.cluster.points.size(), ":", absl::StrFormat("%.7f", c.score.score));
  }
  absl::StrAppend(&l, " | t");
  for (const auto& p : out.people)
    absl::StrAppend(&l, " ", p.id, absl::StrFormat(":%.5f:%.5f", p.x, p.y));
  return l;
}

std::vector<std::string> Outputs(const std::vector<ScanFrame>& frames) {
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  auto classifier = model_store::LoadLegClassifier(config.perception().classifier());
  EXPECT_TRUE(classifier.ok()) << classifier.status();
  if (!classifier.ok()) return {};
  PerceptionPipeline pipeline(config.perception(), config.tracker(), std::move(*classifier));
  std::vector<std::string> lines;
  for (const auto& f : frames) lines.push_back(Line(pipeline.Process(f.scan, f.sensor_pose)));
  return lines;
}

// Whether two lines agree: the same counts, sizes and ids, the numbers within
// their tolerances.
bool Same(const std::string& a, const std::string& b) {
  const std::vector<std::string> x = absl::StrSplit(a, ' '), y = absl::StrSplit(b, ' ');
  if (x.size() != y.size()) return false;
  bool tracks = false;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] == "|") tracks = true;
    const std::vector<std::string> u = absl::StrSplit(x[i], ':'), v = absl::StrSplit(y[i], ':');
    if (u.size() != v.size() || u[0] != v[0]) return false;
    for (size_t k = 1; k < u.size(); ++k) {
      if (std::abs(std::stod(u[k]) - std::stod(v[k])) > (tracks ? 1e-5 : 1e-6)) return false;
    }
  }
  return true;
}

void Compare(const std::string& name, const std::vector<std::string>& lines) {
  const std::string path = GoldenPath(name);
  if (std::getenv("LEGD_UPDATE_GOLDEN") != nullptr) {
    std::ofstream out(path);
    for (const auto& l : lines) out << l << "\n";
    std::printf("recorded %zu scans in %s\n", lines.size(), path.c_str());
    return;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in.good()) << path << " is missing: record it with LEGD_UPDATE_GOLDEN=1";
  std::vector<std::string> golden;
  for (std::string l; std::getline(in, l);) golden.push_back(l);
  ASSERT_EQ(lines.size(), golden.size()) << name << ": scans";
  int differing = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (Same(lines[i], golden[i])) continue;
    if (++differing <= 3)
      ADD_FAILURE() << name << " scan " << i << ":\n  now  " << lines[i] << "\n  was  "
                    << golden[i];
  }
  EXPECT_EQ(differing, 0) << name << ": scans whose outputs changed";
}

std::vector<ScanFrame> Bag(const std::string& file) {
  auto d = bag::LoadAnnotatedBag(DataDir() + "/leg_tracker_benchmarks/" + file);
  EXPECT_TRUE(d.ok()) << d.status();
  return d.ok() ? d->frames : std::vector<ScanFrame>();
}

std::vector<ScanFrame> Synthetic(int beams, int scans) {
  std::vector<ScanFrame> frames(scans);
  for (int i = 0; i < scans; ++i) {
    frames[i].scan = bench::SyntheticR2000Scan(beams, 1000 + i);
    // 20 Hz, so the tracker runs as on a sensor.
    frames[i].scan.acquisition_time = absl::UnixEpoch() + absl::Milliseconds(50 * i);
  }
  return frames;
}

TEST(PipelineGoldenTest, GeneralTrackingMoving1) {
  Compare("general_tracking_moving_1", Outputs(Bag("general_tracking_moving_1.bag")));
}
TEST(PipelineGoldenTest, PersonFollowingOutdoor1) {
  Compare("person_following_outdoor_1", Outputs(Bag("person_following_outdoor_1.bag")));
}
TEST(PipelineGoldenTest, SyntheticR2000At3600Beams) {
  Compare("synthetic_r2000_3600", Outputs(Synthetic(3600, 60)));
}
TEST(PipelineGoldenTest, SyntheticR2000At8400Beams) {
  Compare("synthetic_r2000_8400", Outputs(Synthetic(8400, 30)));
}

}  // namespace
}  // namespace legd::pipeline
