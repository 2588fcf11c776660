// Every shipped scenario loads; every kind of bad scenario is refused with
// a message that names the field.

#include "sim/scenario_loader.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace legd::sim {
namespace {

using ::testing::HasSubstr;

TEST(ScenarioLoaderTest, EveryShippedScenarioLoads) {
  const auto names = BuiltInScenarioNames();
  EXPECT_THAT(names,
              ::testing::UnorderedElementsAre("crossing", "crowd", "long_skirt", "messy_indoor",
                                              "occlusion", "open_field", "side_by_side"));
  for (const auto& n : names) {
    auto s = LoadScenario(n);
    ASSERT_TRUE(s.ok()) << n << ": " << s.status();
    EXPECT_EQ(s->name(), n);
  }
  const auto messy = *LoadScenario("messy_indoor");
  EXPECT_EQ(messy.people_size(), 5);
  int leg_like = 0;
  for (const auto& c : messy.circles()) leg_like += c.radius_m() <= 0.05;
  EXPECT_EQ(leg_like, 5);
  EXPECT_GE(messy.walls_size(), 4);
  EXPECT_EQ(LoadScenario("open_field")->people_size(), 5);
  EXPECT_GT(LoadScenario("long_skirt")->people(0).skirt_radius_m(), 0.2);
  // The crowd: 8-12 walkers round the target.
  const auto crowd = *LoadScenario("crowd");
  EXPECT_GE(crowd.people_size() - 1, 8);
  EXPECT_LE(crowd.people_size() - 1, 12);
}

TEST(ScenarioLoaderTest, FilesLoadAndMissingOnesAreNotFound) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/mine.textproto";
  std::ofstream(path)
      << "name: \"mine\" people { id: 1 path { waypoints { x_m: 1 } waypoints { x_m: 2 } } }\n";
  auto s = LoadScenario(path);
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->people(0).gait().leg_radius_m(), 0.06);  // defaults made explicit
  EXPECT_EQ(LoadScenario(dir + "/nope.textproto").status().code(), absl::StatusCode::kNotFound);
  const auto unknown = LoadScenario("atlantis");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(unknown.status().message()), HasSubstr("messy_indoor"));
  std::filesystem::remove(path);
}

TEST(ScenarioLoaderTest, EveryValidationError) {
  const std::string person = "people { id: 1 path { waypoints { x_m: 1 } waypoints { x_m: 2 } } } ";
  const struct {
    const char* text;
    const char* says;
  } cases[] = {
      {"name: \"x\" gravity: 9.8", "gravity"},              // unknown field, with line:column
      {"name: \"x\" people { id: 1 path { ", "<test>:1:"},  // syntax
      {"", "name"},                                         // nonempty
      {"name: \"x\" walls { from { x_m: 1 } }", "walls[0]: needs from and to"},
      {"name: \"x\" walls { from { x_m: 1 } to { x_m: 1 } }", "walls[0]: has zero length"},
      {"name: \"x\" circles { radius_m: 1 }", "circles[0]: needs center and radius_m"},
      {"name: \"x\" circles { center { x_m: 1 } radius_m: 0 }", "radius_m"},
      {"name: \"x\" polygons { vertices { x_m: 1 } vertices { x_m: 2 } }",
       "polygons[0]: needs at least 3"},
      {"name: \"x\" polygons { vertices { x_m: 1 } vertices { x_m: 1 } vertices { y_m: 2 } }",
       "polygons[0].vertices[0]: repeats"},
      {"name: \"x\" people { path { waypoints { x_m: 1 } waypoints { x_m: 2 } } }", "people[0].id"},
      {"name: \"x\" people { id: 1 }", "people[0]: needs a motion"},
      {"name: \"x\" people { id: 1 path { waypoints { x_m: 1 } } }",
       "people[0].path: needs at least 2"},
      {"name: \"x\" people { id: 1 path { waypoints { x_m: 1 } waypoints { x_m: 1 } } }",
       "people[0].path.waypoints[1]: repeats"},
      {"name: \"x\" people { id: 1 random_walk { start { x_m: 1 } } }",
       "needs start, area_min and area_max"},
      {"name: \"x\" people { id: 1 random_walk { start { x_m: 1 } area_min { x_m: 2 y_m: -1 } "
       "area_max { x_m: 0 y_m: 1 } } }",
       "area_min must be below area_max"},
      {"name: \"x\" people { id: 1 random_walk { start { x_m: 9 } area_min { x_m: -1 y_m: -1 } "
       "area_max { x_m: 1 y_m: 1 } } }",
       "start: is outside the area"},
      {"name: \"x\" people { id: 1 speed_mps: 7 path { waypoints { x_m: 1 } waypoints { x_m: 2 } } "
       "}",
       "speed_mps"},
      {"name: \"x\" people { id: 1 gait { leg_radius_m: 0.5 } path { waypoints { x_m: 1 } "
       "waypoints { x_m: 2 } } }",
       "leg_radius_m"},
      {"name: \"x\" lidar { samples_per_scan: 1000 }", "lidar: samples_per_scan 1000"},
      {"name: \"x\" lidar { samples_per_scan: 25200 scan_frequency_hz: 50 }", "sampling_rate_max"},
      {"name: \"x\" lidar { range_noise_m: -1 }", "range_noise_m"},
      {"name: \"x\" lidar { scan_frequency_hz: 5 }", "scan_frequency_hz 5 is outside 10..50"},
      {"name: \"x\" lidar { model: SIM_LIDAR_MODEL_GENERIC samples_per_scan: 50 }",
       "samples_per_scan"},
      {"name: \"x\" lidar { model: SIM_LIDAR_MODEL_UNSPECIFIED }", "model"},
      {"name: \"x\" duration_s: 0", "duration_s"},
  };
  for (const auto& c : cases) {
    const auto s = ParseScenario(c.text, "<test>");
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(std::string(s.status().message()), HasSubstr(c.says)) << c.text;
  }
  const auto dup = ParseScenario("name: \"x\" " + person + person, "<test>");
  EXPECT_THAT(std::string(dup.status().message()), HasSubstr("people[1].id: id 1 is used twice"));
}

TEST(ScenarioLoaderTest, AGenericLaserTakesAnyCountAndRate) {
  // 0.35° at 5 Hz: a Hokuyo's resolution at a slow laser's rate, neither of
  // which the R2000 has.
  const auto s = ParseScenario(
      "name: \"x\" lidar { model: SIM_LIDAR_MODEL_GENERIC samples_per_scan: 1029 "
      "scan_frequency_hz: 5 }",
      "<test>");
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_EQ(s->lidar().samples_per_scan(), 1029);
}

}  // namespace
}  // namespace legd::sim
