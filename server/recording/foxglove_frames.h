#pragma once

#include <string>

#include "base/rigid2.h"
#include "foxglove/FrameTransform.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"

namespace legd::recording {

// legd's frames as Foxglove's well-known schemas, so a recording (and the
// Foxglove live connection) shows in Foxglove's 3D panel with no plugin.
// Pure functions of the frames. Each SceneUpdate first deletes what the
// previous one of its kind drew, so it shows exactly the frame's contents.

foxglove::LaserScan FoxgloveLaserScan(const v1::Scan& scan);

// The LiDAR on the robot's base (static), stamped at `scan`'s time.
foxglove::FrameTransform SensorOnBase(const v1::Scan& scan, const std::string& base_frame_id,
                                      const Rigid2& sensor_on_base);
// The base in the odometry frame, from the scan's odometry pose (the
// sensor's) and where the sensor sits on the base. `scan` has one.
foxglove::FrameTransform BaseInOdom(const v1::Scan& scan, const std::string& odom_frame_id,
                                    const std::string& base_frame_id, const Rigid2& sensor_on_base);

// People: a cylinder per track (confirmed blue, occluded grey), its id, and
// its velocity as an arrow.
foxglove::SceneUpdate FoxglovePeople(const v1::TrackFrame& tracks);
// Leg clusters: a disc per cluster as wide as it, legs orange, others grey.
foxglove::SceneUpdate FoxgloveClusters(const v1::LegClusterFrame& clusters);
// The target: a ring where the lock places it, coloured by lock state
// (locked green, occluded or searching amber), with the state's name;
// nothing while unlocked or lost.
foxglove::SceneUpdate FoxgloveTarget(const v1::TargetLock& lock);
// The stop zone around the base (footprint plus margin): red while the
// robot is held still (a zero setpoint, whatever its reason), green while
// it moves.
foxglove::SceneUpdate FoxgloveStopZone(const v1::VelocitySetpoint& setpoint, double stop_radius_m);

}  // namespace legd::recording
