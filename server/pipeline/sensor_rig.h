#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "base/rigid2.h"
#include "server/tracking/people_tracker.h"

namespace legd::pipeline {

// One LiDAR of the robot: its name ("" on a robot with one), its frame in
// the API, where it sits on the base, and whether it watches the stop zone.
struct RigSensor {
  std::string name;
  std::string frame_id;
  Rigid2 on_base;
  bool watches_stop_zone = true;
};

// The robot's LiDARs and the frame their people are reported in. Each
// scan is detected in its own LiDAR's frame and tracked in the fixed frame;
// the tracks, the target lock and following then need one frame whatever
// LiDAR the scan came from: with one LiDAR its own, with several the base
// (the reference). Pure.
class SensorRig {
 public:
  // `sensors` not empty; `base_frame_id` names the reference with several.
  // `source_poses`: whether the poses the sources bring with their scans
  // are in one frame (one LiDAR; simulated LiDARs of one world), else only
  // the wheels' odometry is (or none).
  SensorRig(std::vector<RigSensor> sensors, const std::string& base_frame_id,
            bool source_poses = true);

  size_t size() const { return sensors_.size(); }
  const RigSensor& sensor(size_t k) const { return sensors_[k]; }
  const RigSensor& reference() const { return reference_; }
  bool source_poses() const { return source_poses_; }

  // LiDAR k's pose in the tracker's fixed frame, from its pose in the
  // odometry frame (`pose`). Without odometry: with one LiDAR none (its own
  // frame is the fixed one, as before there were several), with several its
  // mounting pose (the base's frame is the fixed one), so their scans
  // agree.
  std::optional<Rigid2> FixedPose(size_t k, const std::optional<Rigid2>& pose) const;

  // Takes the people of LiDAR k's scan, tracked with `fixed` (FixedPose),
  // from its frame into the reference's; returns the reference's pose in
  // the fixed frame.
  std::optional<Rigid2> ToReference(size_t k, const std::optional<Rigid2>& fixed,
                                    std::vector<tracking::TrackedPerson>* people) const;

 private:
  std::vector<RigSensor> sensors_;
  RigSensor reference_;
  bool source_poses_;
};

}  // namespace legd::pipeline
