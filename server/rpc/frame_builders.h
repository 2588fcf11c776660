#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "base/laser_scan.h"
#include "google/protobuf/timestamp.pb.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"
#include "server/following/following_listener.h"
#include "server/perception/leg_detector.h"
#include "server/rpc/frame_transform.h"
#include "server/rpc/track_filter.h"
#include "server/tracking/people_tracker.h"

namespace legd::rpc {

// The one place the pipeline's output becomes the API's messages: the gRPC
// streams (LivePublisher) and the live view's frame (web/view_frame) both
// build theirs here, so the page shows what the streams send. Pure. None of
// them sets `sequence` or `publish_time`: those are the topic's.

// An absl::Time as a Timestamp; unset for an infinite time.
google::protobuf::Timestamp ToProtoTime(absl::Time t);

// The scan as StreamScans sends it, in `frame_id` (its LiDAR's frame).
void BuildScan(const LaserScan& scan, uint64_t scan_sequence, uint64_t scan_number,
               const std::string& frame_id, v1::Scan* m);

// The scan's clusters in frame `f`: every cluster, or the legs only.
void BuildClusterFrame(const LaserScan& scan, uint64_t scan_sequence,
                       const std::vector<perception::LegCandidate>& clusters, const TargetFrame& f,
                       bool legs_only, const std::string& sensor, v1::LegClusterFrame* m);

// The people one scan left, with what places them: what a TrackFrame is
// built from.
struct PeopleAfterScan {
  std::vector<tracking::TrackedPerson> people;
  std::optional<Rigid2> pose;  // the sensor in the fixed frame
  absl::Time acquisition_time;
  uint64_t scan_sequence = 0;
  std::string sensor;
};

// The frame StreamTracks and GetTracks send for `after`, filtered by `only`
// in its frame.
void BuildTrackFrame(const FrameTransform& transform, const PeopleAfterScan& after,
                     const TrackFilter& only, v1::TrackFrame* m);

// The lock as StreamTargetLock sends it, in `frame`, with the lock's gates.
struct LockGates {
  double bearing_rate_radps = 0;
  double displacement_m = 0;
};
void BuildTargetLock(const following::LockSnapshot& s, const FrameTransform& transform,
                     v1::CoordinateFrame frame, const LockGates& gates, v1::TargetLock* m);

// The setpoint as StreamVelocitySetpoints sends it (in the base frame).
void BuildSetpoint(const following::VelocitySetpoint& sp, const std::string& base_frame_id,
                   v1::VelocitySetpoint* m);

}  // namespace legd::rpc
