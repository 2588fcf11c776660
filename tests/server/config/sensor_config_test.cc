// A robot's LiDARs in the config: source.sensors, each with its source in
// short or typed, and the rules across them.

#include "server/config/sensor_config.h"

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "google/protobuf/text_format.h"
#include "gtest/gtest.h"
#include "proto/oneof_copy.h"
#include "server/config/config_loader.h"
#include "tests/testing/subprocess.h"

namespace legd::config {
namespace {

using ::testing::HasSubstr;

// A stand-in for the source registry's parser: sim://NAME and ingest://NAME.
absl::Status Parse(const std::string& uri, v1::SourceConfig* source) {
  source->clear_lidar();
  if (uri == "none" || uri.empty()) return absl::OkStatus();
  if (uri.rfind("sim://", 0) == 0) {
    source->mutable_sim()->set_scenario(uri.substr(6));
  } else if (uri.rfind("ingest://", 0) == 0) {
    source->mutable_ingest()->set_name(uri.substr(9));
  } else {
    return absl::InvalidArgumentError("want sim:// or ingest://");
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::DaemonConfig> Build(const std::string& text,
                                       const DaemonConfigOverrides& o = {}) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = dir + "/c.textproto";
  std::ofstream(path) << text;
  DeviceUriParsers parsers;
  parsers.source = Parse;
  auto c = BuildDaemonConfig(path, o, parsers);
  std::filesystem::remove_all(dir);
  return c;
}

const char* kTwo =
    "source {\n"
    "  sensors { name: \"front\" x_m: 0.3 lidar_uri: \"sim://crossing\" }\n"
    "  sensors { name: \"back\" x_m: -0.3 yaw_rad: 3.14159 sim { scenario: \"crossing\" } }\n"
    "}\n";

TEST(SensorConfigTest, EachSensorsUriBecomesItsTypedSource) {
  auto c = Build(kTwo);
  ASSERT_TRUE(c.ok()) << c.status();
  ASSERT_EQ(c->source().sensors_size(), 2);
  const v1::SensorConfig& front = c->source().sensors(0);
  EXPECT_EQ(front.sim().scenario(), "crossing");
  EXPECT_EQ(front.lidar_uri(), "") << "the short form is spent";
  EXPECT_EQ(front.frame_id(), "laser_front");
  EXPECT_TRUE(front.has_covers_stop_zone()) << "each sensor is shown whole";
  EXPECT_EQ(front.sim().seed(), 1u);
  EXPECT_EQ(c->source().sensors(1).frame_id(), "laser_back");
  // The one-LiDAR default is not run beside them.
  EXPECT_EQ(c->source().lidar_case(), v1::SourceConfig::LIDAR_NOT_SET);
  EXPECT_EQ(c->source().lidar_uri(), "");
  // What --print_config writes reads back the same.
  std::string printed;
  ASSERT_TRUE(google::protobuf::TextFormat::PrintToString(*c, &printed));
  auto again = Build(printed);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->DebugString(), c->DebugString());
  // The sensors, as the daemon runs them.
  const auto sensors = SensorsOf(*c);
  ASSERT_EQ(sensors.size(), 2u);
  EXPECT_EQ(sensors[1].name(), "back");
}

TEST(SensorConfigTest, OneLidarIsTheListOfOneAtRobotSensor) {
  auto c = Build(
      "robot { sensor_x_m: 0.2 sensor_frame_id: \"front_laser\" } source { lidar_uri: \"sim://x\" "
      "}");
  ASSERT_TRUE(c.ok()) << c.status();
  const auto sensors = SensorsOf(*c);
  ASSERT_EQ(sensors.size(), 1u);
  EXPECT_EQ(sensors[0].name(), "");
  EXPECT_EQ(sensors[0].frame_id(), "front_laser");
  EXPECT_EQ(sensors[0].x_m(), 0.2);
  EXPECT_EQ(sensors[0].sim().scenario(), "x");
  c = Build("source { lidar_uri: \"none\" }");
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_TRUE(SensorsOf(*c).empty());
}

TEST(SensorConfigTest, TheRulesAcrossSensors) {
  const struct {
    std::string text;
    const char* says;
  } cases[] = {
      {"source { lidar_uri: \"sim://x\" sensors { name: \"a\" lidar_uri: \"sim://x\" } }",
       "not both"},
      {"robot { sensor_x_m: 0.1 } source { sensors { name: \"a\" lidar_uri: \"sim://x\" } }",
       "robot.sensor_x_m"},
      {"source { sensors { name: \"a\" lidar_uri: \"sim://x\" } sensors { name: \"a\" lidar_uri: "
       "\"sim://x\" } }",
       "source.sensors[1].name: 'a' is taken"},
      {"source { sensors { name: \"a\" lidar_uri: \"sim://x\" } sensors { name: \"b\" frame_id: "
       "\"laser_a\" "
       "lidar_uri: \"sim://x\" } }",
       "source.sensors[1].frame_id"},
      {"source { sensors { name: \"a\" frame_id: \"base_link\" lidar_uri: \"sim://x\" } }",
       "base or odometry"},
      {"source { sensors { name: \"a\" } }",
       "source.sensors[0].lidar_uri: a sensor needs a source"},
      {"source { sensors { name: \"a\" lidar_uri: \"none\" } }", "needs a source"},
      {"source { sensors { name: \"a\" lidar_uri: \"bag://x\" } }",
       "source.sensors[0].lidar_uri: want sim://"},
      {"source { sensors { name: \"a\" lidar_uri: \"sim://x\" sim { } } }", "not both"},
      {"source { sensors { lidar_uri: \"sim://x\" } }",
       "source.sensors[0].name: must not be empty"},
      {"source { sensors { name: \"a\" x_m: 11 lidar_uri: \"sim://x\" } }",
       "source.sensors[0].x_m"},
      {"source { sensors { name: \"a\" covers_stop_zone: false lidar_uri: \"sim://x\" } }",
       "covers the stop zone"},
      {"source { sensors { name: \"a\" lidar_uri: \"ingest://a\" } sensors { name: \"b\" "
       "lidar_uri: \"ingest://b\" } }",
       "at most one sensor is fed"},
      {"source { sensors { name: \"a\" lidar_uri: \"sim://x\" } sensors { name: \"b\" lidar_uri: "
       "\"ingest://b\" } }",
       "do not mix them"},
      {"source { sensors { name: \"a\" lidar_uri: \"sim://x\" } sensors { name: \"b\" lidar_uri: "
       "\"sim://y\" } }",
       "share one world"},
      {"source { sensors { name: \"a b\" lidar_uri: \"sim://x\" } }", "letters, digits"},
      {"source { sensors { name: \"a\" bag { path: \"/x.bag\" } } }",
       "a recording carries one LiDAR"},
      {"source { sensors { name: \"a\" hokuyo { host: \"10.0.0.2\" } } "
       "sensors { name: \"b\" hokuyo { host: \"10.0.0.2\" } } }",
       "source.sensors[1].lidar_uri: the same device"},
  };
  for (const auto& c : cases) {
    auto r = Build(c.text);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(c.says)) << c.text;
  }
}

TEST(SensorConfigTest, TheLidarFlagReplacesTheSensors) {
  DaemonConfigOverrides o;
  o.lidar_uri = "sim://atrium";
  auto c = Build(kTwo, o);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->source().sensors_size(), 0);
  EXPECT_EQ(c->source().sim().scenario(), "atrium");
}

// SensorConfig's `lidar` is SourceConfig's: every kind registered for one
// is there for the other.
TEST(SensorConfigTest, TheSensorsOneofIsTheSourcesOneof) {
  EXPECT_TRUE(
      SameOneof(*v1::SourceConfig::descriptor(), *v1::SensorConfig::descriptor(), "lidar").ok());
  EXPECT_TRUE(
      SameOneof(*v1::SensorConfig::descriptor(), *v1::SourceConfig::descriptor(), "lidar").ok());
  EXPECT_FALSE(
      SameOneof(*v1::SourceConfig::descriptor(), *v1::MotorsConfig::descriptor(), "lidar").ok());
  v1::SourceConfig source;
  source.mutable_hokuyo()->set_host("10.0.0.9");
  v1::SensorConfig sensor;
  sensor.mutable_sim();
  ASSERT_TRUE(CopyOneof(source, "lidar", &sensor).ok());
  EXPECT_FALSE(sensor.has_sim()) << "the member set before is cleared";
  EXPECT_EQ(sensor.hokuyo().host(), "10.0.0.9");
  v1::MotorsConfig motors;
  EXPECT_EQ(CopyOneof(source, "lidar", &motors).code(), absl::StatusCode::kInternal);
}

}  // namespace
}  // namespace legd::config
