// CLEAR MOT conformance against ../shared/data/motmetrics: py-motmetrics's own
// test cases, Bernardin's CLEAR 2007 example, TUD boxes with 1 - IoU, and the
// metre-based laser case, under each evaluator's conventions.

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "server/evaluation/clear_mot.h"
#include "tests/testing/subprocess.h"

namespace legd::evaluation {
namespace {

using nlohmann::json;

std::string DataDir() { return legd::testing::DataDir() + "/motmetrics/"; }

json LoadJson(const std::string& rel) {
  std::ifstream in(DataDir() + rel);
  EXPECT_TRUE(in.good()) << rel;
  return json::parse(in);
}

double Num(const json& v) {
  if (v.is_null()) return NAN;
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
    return std::stod(s);
  }
  return v.get<double>();
}

void ExpectNearOrBothNan(double got, double want, double tol, const std::string& what) {
  if (std::isnan(want) || std::isinf(want)) {
    EXPECT_EQ(std::isnan(got), std::isnan(want)) << what;
    if (std::isinf(want)) {
      EXPECT_EQ(got, want) << what;
    }
    return;
  }
  EXPECT_NEAR(got, want, tol) << what;
}

// Feeds every frame of a unit case to `acc`.
void FeedUnitCase(const json& c, ClearMotAccumulator* acc) {
  for (const auto& f : c["frames"]) {
    std::vector<int64_t> oids, hids;
    for (const auto& o : f["oids"]) oids.push_back(static_cast<int64_t>(Num(o)));
    for (const auto& h : f["hids"]) hids.push_back(static_cast<int64_t>(Num(h)));
    Eigen::MatrixXd d(oids.size(), hids.size());
    for (size_t i = 0; i < oids.size(); ++i) {
      for (size_t j = 0; j < hids.size(); ++j) d(i, j) = Num(f["dist"][i][j]);
    }
    acc->UpdateDistances(f["frame"].get<int64_t>(), oids, hids, d);
  }
}

MotSummary RunUnitCase(const json& c, const MotConventions& conv) {
  ClearMotAccumulator acc(conv);
  FeedUnitCase(c, &acc);
  return acc.Summary();
}

TEST(ClearMotConformanceTest, PyMotMetricsUnitCases) {
  const json cases = LoadJson("unit_cases.json")["cases"];
  ASSERT_GE(cases.size(), 8u);
  for (const auto& c : cases) {
    const std::string name = c["name"];
    // Distances are given; NaN is the only "not pairable".
    const MotSummary s = RunUnitCase(c, MotConventions::PyMotMetrics(INFINITY));
    const json& r = c["computed_by_reference"];
    EXPECT_EQ(s.frames, r["num_frames"].get<int64_t>()) << name;
    EXPECT_EQ(s.matches, r["num_matches"].get<int64_t>()) << name;
    EXPECT_EQ(s.switches, r["num_switches"].get<int64_t>()) << name;
    EXPECT_EQ(s.transfers, r["num_transfer"].get<int64_t>()) << name;
    EXPECT_EQ(s.ascends, r["num_ascend"].get<int64_t>()) << name;
    EXPECT_EQ(s.migrates, r["num_migrate"].get<int64_t>()) << name;
    EXPECT_EQ(s.false_positives, r["num_false_positives"].get<int64_t>()) << name;
    EXPECT_EQ(s.misses, r["num_misses"].get<int64_t>()) << name;
    EXPECT_EQ(s.ground_truth, r["num_objects"].get<int64_t>()) << name;
    EXPECT_EQ(s.predictions, r["num_predictions"].get<int64_t>()) << name;
    EXPECT_EQ(s.fragmentations, r["num_fragmentations"].get<int64_t>()) << name;
    ExpectNearOrBothNan(s.mota(), Num(r["mota"]), 1e-12, name + " mota");
    ExpectNearOrBothNan(s.motp(), Num(r["motp"]), 1e-12, name + " motp");
    // What the source tests assert literally.
    const json& e = c["expected_from_test_asserts"];
    if (e.contains("mota")) ExpectNearOrBothNan(s.mota(), Num(e["mota"]), 1e-9, name);
    if (e.contains("num_switches")) {
      EXPECT_EQ(s.switches, e["num_switches"].get<int64_t>()) << name;
    }
  }
}

// The daemon's online counters keep no per-frame records: same counts on
// every unit case, nothing retained.
TEST(ClearMotConformanceTest, CountsOnlyGivesTheSameCountsAndKeepsNoRecords) {
  const json doc = LoadJson("unit_cases.json");
  int cases = 0;
  for (const auto& c : doc["cases"]) {
    ClearMotAccumulator all(MotConventions::PyMotMetrics(INFINITY));
    ClearMotAccumulator counts(MotConventions::PyMotMetrics(INFINITY),
                               ClearMotAccumulator::Records::kCountsOnly);
    FeedUnitCase(c, &all);
    FeedUnitCase(c, &counts);
    const MotSummary a = all.running(), b = counts.running();
    EXPECT_EQ(a.matches, b.matches) << c["name"].get<std::string>();
    EXPECT_EQ(a.switches, b.switches);
    EXPECT_EQ(a.misses, b.misses);
    EXPECT_EQ(a.false_positives, b.false_positives);
    EXPECT_EQ(a.ground_truth, b.ground_truth);
    EXPECT_DOUBLE_EQ(a.distance_sum, b.distance_sum);
    EXPECT_TRUE(counts.events().empty());
    EXPECT_EQ(counts.Summary().fragmentations, 0);
    ++cases;
  }
  EXPECT_GT(cases, 5);
}

TEST(ClearMotConformanceTest, PyMotMetricsEventSequences) {
  const json doc = LoadJson("unit_cases.json");
  for (const auto& c : doc["cases"]) {
    if (!c.contains("mot_events")) continue;
    ClearMotAccumulator acc(MotConventions::PyMotMetrics(INFINITY));
    FeedUnitCase(c, &acc);
    // Compare as multisets per frame (the order within a frame may differ).
    std::multiset<std::string> want, got;
    for (const auto& e : c["mot_events"]) {
      std::ostringstream k;
      k << e["frame"].get<int64_t>() << " " << e["type"].get<std::string>() << " "
        << (e["oid"].is_null() ? -1 : static_cast<int64_t>(Num(e["oid"]))) << " "
        << (e["hid"].is_null() ? -1 : static_cast<int64_t>(Num(e["hid"])));
      want.insert(k.str());
    }
    for (const auto& e : acc.events()) {
      std::ostringstream k;
      k << e.frame << " " << MotEventTypeName(e.type) << " " << e.oid.value_or(-1) << " "
        << e.hid.value_or(-1);
      got.insert(k.str());
    }
    EXPECT_EQ(got, want) << c["name"].get<std::string>();
  }
}

TEST(ClearMotConformanceTest, LeighPortOnUnitCases) {
  const json doc = LoadJson("unit_cases.json");
  for (const auto& c : doc["cases"]) {
    const std::string name = c["name"];
    MotConventions conv = MotConventions::Leigh2015();
    conv.threshold = INFINITY;
    const MotSummary s = RunUnitCase(c, conv);
    const json& r = c["leg_tracker_clear_mot_port"];
    EXPECT_EQ(s.matches, r["correct"].get<int64_t>()) << name;
    EXPECT_EQ(s.switches, r["id_switches"].get<int64_t>()) << name;
    EXPECT_EQ(s.misses, r["misses"].get<int64_t>()) << name;
    EXPECT_EQ(s.false_positives, r["false_positives"].get<int64_t>()) << name;
    EXPECT_EQ(s.ground_truth, r["total_objects"].get<int64_t>()) << name;
    if (!r["MOTA"].is_null()) {
      EXPECT_NEAR(s.mota(), Num(r["MOTA"]), 1e-12) << name;
    }
    if (!r["MOTP"].is_null() && s.detections() > 0) {
      EXPECT_NEAR(s.motp(), Num(r["MOTP"]), 1e-12) << name;
    }
  }
}

// "<time> [<id> <x> <y> <z>]*" per line; ids mapped to integers by first appearance.
std::vector<std::vector<MotObject>> ReadBernardin(const std::string& path,
                                                  std::map<std::string, int64_t>* ids) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<MotObject>> frames;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::istringstream ss(line);
    double t;
    ss >> t;
    std::vector<MotObject> objs;
    std::string id;
    double x, y, z;
    while (ss >> id >> x >> y >> z) {
      auto it = ids->emplace(id, static_cast<int64_t>(ids->size())).first;
      objs.push_back({it->second, x, y});
    }
    frames.push_back(objs);
  }
  return frames;
}

TEST(ClearMotConformanceTest, Clear2007ExamplePadded) {
  std::map<std::string, int64_t> gid, hid;
  const auto gt = ReadBernardin(DataDir() + "clear2007_MOTscore/GroundTruth_A_padded.txt", &gid);
  const auto hy = ReadBernardin(DataDir() + "clear2007_MOTscore/Hypos_A_padded.txt", &hid);
  ASSERT_EQ(gt.size(), hy.size());
  for (const auto& conv : {MotConventions::Bernardin2007(500), MotConventions::PyMotMetrics(500)}) {
    ClearMotAccumulator acc(conv);
    for (size_t f = 0; f < gt.size(); ++f)
      acc.UpdatePositions(static_cast<int64_t>(f), gt[f], hy[f]);
    const MotSummary s = acc.Summary();
    EXPECT_EQ(s.ground_truth, 232);
    EXPECT_EQ(s.detections(), 220);
    EXPECT_EQ(s.misses, 12);
    EXPECT_EQ(s.false_positives, 12);
    EXPECT_EQ(s.switches, 0);
    EXPECT_NEAR(s.mota(), 0.896552, 1e-6);
    EXPECT_NEAR(s.motp(), 232.416, 1e-3);
  }
}

struct Box {
  int64_t id;
  double l, t, w, h;
};

std::map<int64_t, std::vector<Box>> ReadMot15(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::map<int64_t, std::vector<Box>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double frame, id;
    Box b;
    ss >> frame >> id >> b.l >> b.t >> b.w >> b.h;
    b.id = static_cast<int64_t>(id);
    out[static_cast<int64_t>(frame)].push_back(b);
  }
  return out;
}

double OneMinusIou(const Box& a, const Box& b) {
  const double ix = std::max(0.0, std::min(a.l + a.w, b.l + b.w) - std::max(a.l, b.l));
  const double iy = std::max(0.0, std::min(a.t + a.h, b.t + b.h) - std::max(a.t, b.t));
  const double inter = ix * iy, uni = a.w * a.h + b.w * b.h - inter;
  return uni > 0 ? 1.0 - inter / uni : 1.0;
}

TEST(ClearMotConformanceTest, TudWithOneMinusIou) {
  const json exp = LoadJson("tud_expected.json")["computed_by_reference"];
  MotSummary overall;
  for (const char* seq : {"TUD-Campus", "TUD-Stadtmitte"}) {
    const auto gt = ReadMot15(DataDir() + seq + "/gt.txt");
    const auto hy = ReadMot15(DataDir() + seq + "/test.txt");
    std::set<int64_t> frames;
    for (const auto& [f, v] : gt) frames.insert(f);
    for (const auto& [f, v] : hy) frames.insert(f);
    ClearMotAccumulator acc(MotConventions::PyMotMetrics(0.5));
    for (int64_t f : frames) {
      const auto& g = gt.count(f) ? gt.at(f) : std::vector<Box>{};
      const auto& h = hy.count(f) ? hy.at(f) : std::vector<Box>{};
      std::vector<int64_t> oids, hids;
      Eigen::MatrixXd d(g.size(), h.size());
      for (size_t i = 0; i < g.size(); ++i) {
        oids.push_back(g[i].id);
        for (size_t j = 0; j < h.size(); ++j) d(i, j) = OneMinusIou(g[i], h[j]);
      }
      for (const auto& b : h) hids.push_back(b.id);
      acc.UpdateDistances(f, oids, hids, d);
    }
    const MotSummary s = acc.Summary();
    const json& r = exp[seq];
    EXPECT_EQ(s.frames, r["num_frames"].get<int64_t>()) << seq;
    EXPECT_EQ(s.matches, r["num_matches"].get<int64_t>()) << seq;
    EXPECT_EQ(s.switches, r["num_switches"].get<int64_t>()) << seq;
    EXPECT_EQ(s.false_positives, r["num_false_positives"].get<int64_t>()) << seq;
    EXPECT_EQ(s.misses, r["num_misses"].get<int64_t>()) << seq;
    EXPECT_EQ(s.fragmentations, r["num_fragmentations"].get<int64_t>()) << seq;
    EXPECT_NEAR(s.mota(), Num(r["mota"]), 1e-9) << seq;
    EXPECT_NEAR(s.motp(), Num(r["motp"]), 1e-9) << seq;
  }
}

std::map<int64_t, std::vector<MotObject>> ReadFrameIdXy(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::map<int64_t, std::vector<MotObject>> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    int64_t frame, id;
    double x, y;
    ss >> frame >> id >> x >> y;
    out[frame].push_back({id, x, y});
  }
  return out;
}

MotSummary RunLaser2d(const MotConventions& conv) {
  const auto gt = ReadFrameIdXy(DataDir() + "laser2d_conformance/gt.csv");
  const auto hy = ReadFrameIdXy(DataDir() + "laser2d_conformance/hyp.csv");
  ClearMotAccumulator acc(conv);
  for (int64_t f = 133; f <= 404; ++f) {
    acc.UpdatePositions(f, gt.count(f) ? gt.at(f) : std::vector<MotObject>{},
                        hy.count(f) ? hy.at(f) : std::vector<MotObject>{});
  }
  return acc.Summary();
}

TEST(ClearMotConformanceTest, Laser2dPyMotMetrics) {
  const json exp = LoadJson("laser2d_conformance/expected.json")["expected"];
  for (const auto& [key, t] : {std::pair<std::string, double>{"pymotmetrics_thr_0.5", 0.5},
                               {"pymotmetrics_thr_0.75", 0.75},
                               {"pymotmetrics_thr_1.0", 1.0}}) {
    const MotSummary s = RunLaser2d(MotConventions::PyMotMetrics(t));
    const json& r = exp[key];
    EXPECT_EQ(s.frames, static_cast<int64_t>(Num(r["num_frames"]))) << key;
    EXPECT_EQ(s.matches, static_cast<int64_t>(Num(r["num_matches"]))) << key;
    EXPECT_EQ(s.switches, static_cast<int64_t>(Num(r["num_switches"]))) << key;
    EXPECT_EQ(s.transfers, static_cast<int64_t>(Num(r["num_transfer"]))) << key;
    EXPECT_EQ(s.false_positives, static_cast<int64_t>(Num(r["num_false_positives"]))) << key;
    EXPECT_EQ(s.misses, static_cast<int64_t>(Num(r["num_misses"]))) << key;
    EXPECT_EQ(s.fragmentations, static_cast<int64_t>(Num(r["num_fragmentations"]))) << key;
    EXPECT_NEAR(s.mota(), Num(r["mota"]), 1e-12) << key;
    EXPECT_NEAR(s.motp(), Num(r["motp"]), 1e-12) << key;
  }
}

TEST(ClearMotConformanceTest, Laser2dLeighPort) {
  const json exp = LoadJson("laser2d_conformance/expected.json")["expected"];
  for (const auto& [key, t] :
       {std::pair<std::string, double>{"leg_tracker_clear_mot_port_thr_0.75", 0.75},
        {"leg_tracker_clear_mot_port_thr_0.5", 0.5}}) {
    MotConventions conv = MotConventions::Leigh2015();
    conv.threshold = t;
    const MotSummary s = RunLaser2d(conv);
    const json& r = exp[key];
    EXPECT_EQ(s.matches, r["correct"].get<int64_t>()) << key;
    EXPECT_EQ(s.switches, r["id_switches"].get<int64_t>()) << key;
    EXPECT_EQ(s.misses, r["misses"].get<int64_t>()) << key;
    EXPECT_EQ(s.false_positives, r["false_positives"].get<int64_t>()) << key;
    EXPECT_NEAR(s.mota(), Num(r["MOTA"]), 1e-12) << key;
    EXPECT_NEAR(s.motp(), Num(r["MOTP_m"]), 1e-12) << key;
  }
}

TEST(ClearMotTest, BearingWindowAndStrictThreshold) {
  MotConventions conv = MotConventions::Leigh2015();
  conv.bearing_window_rad = std::make_pair(-0.5, 0.5);
  ClearMotAccumulator acc(conv);
  // gt 1 ahead (inside), gt 2 to the left (outside, ignored with its hypothesis).
  acc.UpdatePositions(0, {{1, 2, 0}, {2, 0, 2}}, {{10, 2.1, 0}, {20, 0, 2.1}});
  // Exactly T apart: Leigh's d < T does not pair them.
  acc.UpdatePositions(1, {{1, 2, 0}}, {{10, 2.75, 0}});
  const auto s = acc.Summary();
  EXPECT_EQ(s.ground_truth, 2);
  EXPECT_EQ(s.matches, 1);
  EXPECT_EQ(s.misses, 1);
  EXPECT_EQ(s.false_positives, 1);
}

}  // namespace
}  // namespace legd::evaluation
