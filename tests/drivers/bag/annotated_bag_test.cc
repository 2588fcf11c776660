// The annotated benchmark bags as datasets, cross-checked against the plain
// text conversions in leg_tracker_benchmarks/derived/.

#include "drivers/bag/annotated_bag.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/subprocess.h"

namespace legd::bag {
namespace {

std::string Bench() { return legd::testing::DataDir() + "/leg_tracker_benchmarks/"; }

struct GtRow {
  int scan;
  int id;
  double x, y;
};

std::vector<GtRow> ReadDerivedGt(const std::string& name) {
  std::ifstream in(Bench() + "derived/" + name + ".gt.csv");
  EXPECT_TRUE(in.good());
  std::vector<GtRow> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    GtRow r;
    double bag_time;
    ss >> r.scan >> bag_time >> r.id >> r.x >> r.y;
    rows.push_back(r);
  }
  return rows;
}

void ExpectGroundTruthMatchesDerived(const std::string& name, size_t scans, size_t records) {
  auto ds = LoadAnnotatedBag(Bench() + name + ".bag");
  ASSERT_TRUE(ds.ok()) << ds.status();
  EXPECT_EQ(ds->frames.size(), scans);
  EXPECT_EQ(ds->ground_truth_records, static_cast<int>(records));
  const auto rows = ReadDerivedGt(name);
  ASSERT_EQ(rows.size(), records);
  size_t total = 0;
  for (const auto& f : ds->frames) total += f.ground_truth.size();
  EXPECT_EQ(total, records);
  for (const auto& r : rows) {
    const auto& gt = ds->frames.at(r.scan).ground_truth;
    bool found = false;
    for (const auto& o : gt) {
      found = found || (o.id == r.id && std::abs(o.x - r.x) < 1e-5 && std::abs(o.y - r.y) < 1e-5);
    }
    EXPECT_TRUE(found) << name << " scan " << r.scan << " id " << r.id;
  }
}

TEST(AnnotatedBagTest, GeneralTrackingMoving1) {
  ExpectGroundTruthMatchesDerived("general_tracking_moving_1", 873, 153);
  auto ds = LoadAnnotatedBag(Bench() + "general_tracking_moving_1.bag");
  ASSERT_TRUE(ds.ok());
  EXPECT_TRUE(ds->has_odometry);
  EXPECT_EQ(ds->scan_topic, "/scan");
  EXPECT_EQ(ds->frames[0].scan.ranges_m.size(), 768u);
  ASSERT_TRUE(ds->frames[0].sensor_pose.has_value());
}

TEST(AnnotatedBagTest, PersonFollowingOutdoor1) {
  ExpectGroundTruthMatchesDerived("person_following_outdoor_1", 7170, 6179);
  auto ds = LoadAnnotatedBag(Bench() + "person_following_outdoor_1.bag");
  ASSERT_TRUE(ds.ok());
  EXPECT_EQ(ds->scan_topic, "/scan_base2");
  EXPECT_FALSE(ds->has_odometry);
}

TEST(AnnotatedBagTest, UriParsingAndBadInput) {
  auto u = ParseBagUri("bag:///data/x.bag?topic=/scan&rate=2");
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->path, "/data/x.bag");
  EXPECT_EQ(u->topic, "/scan");
  EXPECT_EQ(u->rate, 2.0);
  EXPECT_TRUE(ParseBagUri("plain/path.bag").ok());
  EXPECT_FALSE(ParseBagUri("r2000://10.0.0.1").ok());
  EXPECT_FALSE(ParseBagUri("bag://").ok());
  EXPECT_FALSE(ParseBagUri("bag://x.bag?speed=3").ok());
  EXPECT_FALSE(ParseBagUri("bag://x.bag?rate=-1").ok());
  EXPECT_FALSE(LoadAnnotatedBag("/nonexistent.bag").ok());
}

}  // namespace
}  // namespace legd::bag
