// sim:// URIs: the scenario, the seed, the duration and another laser for
// the same scene, each checked.

#include "sim/sim_uri.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::sim {
namespace {

using ::testing::HasSubstr;

TEST(SimUriTest, KeysAndValues) {
  auto u = LoadSimUri("sim://crossing?seed=42&duration_s=12.5");
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->scenario_name, "crossing");
  EXPECT_EQ(u->seed, 42u);
  EXPECT_EQ(u->duration_s, 12.5);
  EXPECT_EQ(LoadSimUri("sim://crossing")->duration_s, 60);
  EXPECT_FALSE(LoadSimUri("sim://crossing?seed=-1").ok());
  EXPECT_FALSE(LoadSimUri("sim://crossing?duration_s=0").ok());
  EXPECT_FALSE(LoadSimUri("sim://crossing?colour=red").ok());
  EXPECT_FALSE(LoadSimUri("bag://crossing").ok());
}

TEST(SimUriTest, AnotherLaserForTheSameScene) {
  auto u = LoadSimUri("sim://messy_indoor?samples_per_scan=3600&scan_frequency_hz=10");
  ASSERT_TRUE(u.ok()) << u.status();
  EXPECT_EQ(u->scenario.lidar().samples_per_scan(), 3600);
  EXPECT_EQ(u->scenario.lidar().scan_frequency_hz(), 10);
  EXPECT_EQ(LoadSimUri("sim://messy_indoor")->scenario.lidar().samples_per_scan(), 900);
}

TEST(SimUriTest, TheLaserKeysAreCheckedAsTheScenariosOwnSettings) {
  // messy_indoor's laser is an R2000: 1000 beams per turn is not one of its settings.
  auto r2000 = LoadSimUri("sim://messy_indoor?samples_per_scan=1000");
  EXPECT_EQ(r2000.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(r2000.status().message(), HasSubstr("lidar"));
  EXPECT_FALSE(LoadSimUri("sim://messy_indoor?scan_frequency_hz=0").ok());
  EXPECT_FALSE(LoadSimUri("sim://messy_indoor?scan_frequency_hz=ten").ok());
  EXPECT_FALSE(LoadSimUri("sim://messy_indoor?samples_per_scan=-5").ok());
}

}  // namespace
}  // namespace legd::sim
