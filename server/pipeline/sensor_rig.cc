#include "server/pipeline/sensor_rig.h"

namespace legd::pipeline {

SensorRig::SensorRig(std::vector<RigSensor> sensors, const std::string& base_frame_id,
                     bool source_poses)
    : sensors_(std::move(sensors)), source_poses_(source_poses || sensors_.size() == 1) {
  if (sensors_.size() == 1) {
    reference_ = sensors_[0];
  } else {
    reference_.frame_id = base_frame_id;
  }
}

std::optional<Rigid2> SensorRig::FixedPose(size_t k, const std::optional<Rigid2>& pose) const {
  if (pose || sensors_.size() == 1) return pose;
  return sensors_[k].on_base;
}

std::optional<Rigid2> SensorRig::ToReference(size_t k, const std::optional<Rigid2>& fixed,
                                             std::vector<tracking::TrackedPerson>* people) const {
  if (sensors_.size() == 1) return fixed;
  // reference <- sensor = (base <- reference)^-1 (base <- sensor); the
  // reference is the base itself.
  const Rigid2& mount = sensors_[k].on_base;
  for (auto& p : *people) {
    double x, y;
    mount.Apply(p.sensor_x, p.sensor_y, &x, &y);
    p.sensor_x = x;
    p.sensor_y = y;
  }
  if (!fixed) return std::nullopt;
  return *fixed * mount.Inverse();
}

}  // namespace legd::pipeline
