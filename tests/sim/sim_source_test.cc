// The daemon's simulation streams through the R2000 emulator and driver, so
// it takes only a laser the R2000 can be; any other is refused before
// anything starts.

#include "sim/sim_source.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/scenario_loader.h"

namespace legd::sim {
namespace {

TEST(SimSourceTest, AGenericLaserIsRefusedWithTheReason) {
  auto sc = ParseScenario(
      "name: \"hokuyo\" lidar { model: SIM_LIDAR_MODEL_GENERIC samples_per_scan: 1029 "
      "scan_frequency_hz: 5 }",
      "<test>");
  ASSERT_TRUE(sc.ok()) << sc.status();
  SimUri uri;
  uri.scenario_name = "hokuyo";
  uri.scenario = *sc;
  const auto source = SimSource::Create(uri, source::SourceContext{});
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(source.status().message()),
              ::testing::HasSubstr("SIM_LIDAR_MODEL_GENERIC"));
}

}  // namespace
}  // namespace legd::sim
