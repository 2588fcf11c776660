// legd-sim's bag export read back: the same scans, poses and ground truth as
// the simulation itself, and the same CLEAR MOT from legd-eval either way.

#include <cmath>
#include <filesystem>

#include "drivers/bag/annotated_bag.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/subprocess.h"
#include "tools/eval/sim_dataset.h"

namespace legd {
namespace {

TEST(LegdSimExportTest, TheBagHoldsTheRunExactly) {
  const std::string dir = testing::MakeTempDir();
  const std::string bag = dir + "/side.bag";
  auto r = testing::RunCommand({testing::BinaryPath("legd-sim"), "--scenario=side_by_side",
                                "--seed=3", "--duration_seconds=5", "--bag=" + bag},
                               dir, absl::Seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("100 scans"));

  auto read = bag::LoadAnnotatedBag(bag);
  ASSERT_TRUE(read.ok()) << read.status();
  auto uri = sim::LoadSimUri("sim://side_by_side?seed=3&duration_s=5");
  ASSERT_TRUE(uri.ok());
  const auto expected = eval::SimulateDataset(*uri);
  ASSERT_EQ(read->frames.size(), expected.frames.size());
  EXPECT_EQ(read->scan_topic, "/scan");
  EXPECT_EQ(read->frame_id, "laser");
  EXPECT_TRUE(read->has_odometry);
  EXPECT_EQ(read->ground_truth_records, expected.ground_truth_records);
  for (size_t i = 0; i < expected.frames.size(); ++i) {
    const auto& a = read->frames[i];
    const auto& b = expected.frames[i];
    ASSERT_EQ(a.scan.ranges_m.size(), b.scan.ranges_m.size());
    for (size_t k = 0; k < a.scan.ranges_m.size(); ++k) {
      ASSERT_TRUE(a.scan.ranges_m[k] == b.scan.ranges_m[k] ||
                  (std::isnan(a.scan.ranges_m[k]) && std::isnan(b.scan.ranges_m[k])));
    }
    EXPECT_NEAR(a.scan.angle_min_rad, b.scan.angle_min_rad, 1e-6);
    ASSERT_EQ(a.ground_truth.size(), b.ground_truth.size()) << "scan " << i;
    for (size_t k = 0; k < a.ground_truth.size(); ++k) {
      EXPECT_EQ(a.ground_truth[k].id, b.ground_truth[k].id);
      EXPECT_NEAR(a.ground_truth[k].x, b.ground_truth[k].x, 1e-9);
      EXPECT_NEAR(a.ground_truth[k].y, b.ground_truth[k].y, 1e-9);
    }
    ASSERT_TRUE(a.sensor_pose.has_value());
    EXPECT_NEAR(a.sensor_pose->x, b.sensor_pose->x, 1e-9);
    EXPECT_NEAR(a.sensor_pose->yaw, b.sensor_pose->yaw, 1e-9);
  }

  const auto eval = [&](const std::string& dataset) {
    // The exported bag annotates every simulated person, as sim:// does.
    auto e = testing::RunCommand(
        {testing::BinaryPath("legd-eval"), "--dataset=" + dataset, "--json", "--annotated=all"},
        dir, absl::Seconds(60));
    EXPECT_EQ(e.exit_code, 0) << e.err;
    return nlohmann::json::parse(e.out, nullptr, false);
  };
  const auto from_bag = eval("bag://" + bag);
  const auto from_sim = eval("sim://side_by_side?seed=3&duration_s=5");
  ASSERT_FALSE(from_bag.is_discarded());
  ASSERT_FALSE(from_sim.is_discarded());
  for (const char* k : {"gt", "matches", "misses", "false_positives", "id_switches", "mota"}) {
    EXPECT_EQ(from_bag[k], from_sim[k]) << k;
  }
  // LaserScan stores its angles as float32, which moves points by < 1e-6 m.
  EXPECT_NEAR(from_bag["motp_m"].get<double>(), from_sim["motp_m"].get<double>(), 1e-5);
  EXPECT_GT(from_sim["gt"].get<int>(), 100);

  r = testing::RunCommand({testing::BinaryPath("legd-sim"), "--scenario=nowhere", "--bag=" + bag},
                          dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("no built-in scenario 'nowhere'"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legd
