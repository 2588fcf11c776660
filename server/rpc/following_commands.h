#pragma once

#include "absl/status/status.h"
#include "legd/v1/following_service.pb.h"
#include "server/rpc/following_control_interface.h"

namespace legd::rpc {

// The control commands of following, as the Following service's request
// messages, each checked once here for every front end that offers it -
// the gRPC service and the live view's JSON API - so a new command needs no
// twin. Authorisation is the front end's (it knows the caller); what a
// command means and which requests are refused is decided here.
class FollowingCommands {
 public:
  explicit FollowingCommands(FollowingControlInterface* control) : control_(control) {}

  // INVALID_ARGUMENT naming the field (CheckLockTarget); NOT_FOUND with
  // reason TRACK_NOT_FOUND or NO_PERSON_NEARBY.
  absl::Status LockTarget(const v1::LockTargetRequest& request);
  void ReleaseTarget();
  void SetFollowing(const v1::SetFollowingRequest& request);
  // Stops first, whatever the request holds - a reason too long must not
  // keep the robot moving - then reports a bad field.
  absl::Status EmergencyStop(const v1::EmergencyStopRequest& request);
  void ClearEmergencyStop();

 private:
  FollowingControlInterface* control_;
};

}  // namespace legd::rpc
