#include "server/config/sensor_config.h"

#include <algorithm>
#include <set>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "proto/oneof_copy.h"

namespace legd::config {

namespace {

std::string Field(int i, const char* field) {
  return absl::StrCat("source.sensors[", i, "].", field);
}

bool ValidName(const std::string& name) {
  return std::all_of(name.begin(), name.end(), [](char c) {
    return absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

absl::Status Invalid(const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", what));
}

}  // namespace

absl::Status ResolveSensors(const SourceUriParser& parse, v1::DaemonConfig* config) {
  v1::SourceConfig* source = config->mutable_source();
  for (int i = 0; i < source->sensors_size(); ++i) {
    v1::SensorConfig* s = source->mutable_sensors(i);
    if (s->frame_id().empty() && !s->name().empty())
      s->set_frame_id(absl::StrCat("laser_", s->name()));
    const bool typed = s->lidar_case() != v1::SensorConfig::LIDAR_NOT_SET;
    if (typed) {
      if (!s->lidar_uri().empty())
        return Invalid(Field(i, "lidar_uri"), "give it or one typed kind, not both");
      continue;
    }
    if (s->lidar_uri().empty() || s->lidar_uri() == "none") {
      return Invalid(Field(i, "lidar_uri"),
                     "a sensor needs a source (a --lidar URI other than none, or a typed kind)");
    }
    if (!parse) continue;  // the URI stays as it is (a config read without the registries)
    v1::SourceConfig parsed;
    if (auto st = parse(s->lidar_uri(), &parsed); !st.ok())
      return Invalid(Field(i, "lidar_uri"), std::string(st.message()));
    RETURN_IF_ERROR(CopyOneof(parsed, "lidar", s));
    s->clear_lidar_uri();
  }
  // The default sim:// URI is for a robot with one LiDAR.
  if (source->sensors_size() > 0 && !source->has_lidar_uri()) source->set_lidar_uri("");
  return absl::OkStatus();
}

absl::Status CheckSensors(const v1::DaemonConfig& config) {
  const v1::SourceConfig& source = config.source();
  if (source.sensors_size() == 0) return absl::OkStatus();
  if (source.lidar_case() != v1::SourceConfig::LIDAR_NOT_SET || !source.lidar_uri().empty()) {
    return Invalid("source.sensors",
                   "give the sensors or source.lidar_uri / one typed source, not both");
  }
  const v1::RobotConfig& robot = config.robot();
  if (robot.sensor_x_m() != 0 || robot.sensor_y_m() != 0 || robot.sensor_yaw_rad() != 0) {
    return Invalid("robot.sensor_x_m, sensor_y_m, sensor_yaw_rad",
                   "with source.sensors each sensor has its own mounting pose (x_m, y_m, yaw_rad); "
                   "leave these at 0");
  }
  std::set<std::string> names, frames, devices;
  int covering = 0, fed = 0, simulated = 0;
  const v1::SimSourceConfig* world = nullptr;
  for (int i = 0; i < source.sensors_size(); ++i) {
    const v1::SensorConfig& s = source.sensors(i);
    if (!ValidName(s.name())) {
      return Invalid(
          Field(i, "name"),
          absl::StrCat("'", s.name(),
                       "': letters, digits, '_' and '-' only (it names a component and a label)"));
    }
    if (!names.insert(s.name()).second)
      return Invalid(Field(i, "name"), absl::StrCat("'", s.name(), "' is taken"));
    if (!frames.insert(s.frame_id()).second) {
      return Invalid(Field(i, "frame_id"),
                     absl::StrCat("'", s.frame_id(), "' is another sensor's"));
    }
    if (s.frame_id() == robot.base_frame_id() || s.frame_id() == robot.odom_frame_id()) {
      return Invalid(Field(i, "frame_id"),
                     absl::StrCat("'", s.frame_id(), "' is the robot's base or odometry frame"));
    }
    if (s.lidar_case() == v1::SensorConfig::LIDAR_NOT_SET && s.lidar_uri().empty()) {
      return Invalid(Field(i, "lidar_uri"), "no source");
    }
    if (s.has_bag() || s.has_capture()) {
      return Invalid(Field(i, "lidar_uri"),
                     "a recording carries one LiDAR: replay it with source.lidar_uri alone");
    }
    // The same device twice (simulated LiDARs share their options by design).
    if (!s.has_sim() && s.lidar_case() != v1::SensorConfig::LIDAR_NOT_SET) {
      v1::SourceConfig device;
      (void)CopyOneof(s, "lidar", &device);
      if (!devices.insert(device.SerializeAsString()).second) {
        return Invalid(Field(i, "lidar_uri"), "the same device as another sensor");
      }
    }
    covering += s.covers_stop_zone() ? 1 : 0;
    fed += s.has_ingest() ? 1 : 0;
    if (s.has_sim()) {
      ++simulated;
      if (world == nullptr) {
        world = &s.sim();
      } else if (s.sim().scenario() != world->scenario() || s.sim().seed() != world->seed()) {
        return Invalid(Field(i, "sim"),
                       "simulated sensors share one world: give them the same scenario and seed");
      }
    }
  }
  if (covering == 0) {
    return Invalid("source.sensors",
                   "at least one sensor covers the stop zone (covers_stop_zone), or nothing "
                   "would keep the robot from driving into what it cannot see");
  }
  if (fed > 1) return Invalid("source.sensors", "at most one sensor is fed by clients (ingest)");
  if (simulated > 0 && simulated < source.sensors_size()) {
    return Invalid("source.sensors",
                   "simulated sensors see a simulated world: do not mix them with real ones");
  }
  return absl::OkStatus();
}

std::vector<v1::SensorConfig> SensorsOf(const v1::DaemonConfig& config) {
  const v1::SourceConfig& source = config.source();
  if (source.sensors_size() > 0) return {source.sensors().begin(), source.sensors().end()};
  if (source.lidar_case() == v1::SourceConfig::LIDAR_NOT_SET) return {};
  v1::SensorConfig one;
  one.set_name("");
  one.set_frame_id(config.robot().sensor_frame_id());
  one.set_x_m(config.robot().sensor_x_m());
  one.set_y_m(config.robot().sensor_y_m());
  one.set_yaw_rad(config.robot().sensor_yaw_rad());
  one.set_covers_stop_zone(true);
  // Both oneofs are the same (a test holds them so): this cannot fail.
  (void)CopyOneof(source, "lidar", &one);
  return {one};
}

}  // namespace legd::config
