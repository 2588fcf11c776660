#include "server/rpc/following_commands.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "proto/status_details.h"
#include "server/rpc/request_validation.h"

namespace legd::rpc {

absl::Status FollowingCommands::LockTarget(const v1::LockTargetRequest& request) {
  RETURN_IF_ERROR(CheckLockTarget(request));
  const absl::Status s =
      request.has_track_id() ? control_->LockTrack(request.track_id()) : control_->LockNearest();
  if (s.code() != absl::StatusCode::kNotFound) return s;
  return request.has_track_id()
             ? WithReason(s, kReasonTrackNotFound, {{"track_id", absl::StrCat(request.track_id())}})
             : WithReason(s, kReasonNoPersonNearby);
}

void FollowingCommands::ReleaseTarget() { control_->Release(); }

void FollowingCommands::SetFollowing(const v1::SetFollowingRequest& request) {
  control_->SetEnabled(request.enabled());
}

absl::Status FollowingCommands::EmergencyStop(const v1::EmergencyStopRequest& request) {
  RETURN_IF_ERROR(control_->SetEmergencyStop(true, LogSafeReason(request.reason())));
  return CheckEmergencyStop(request);
}

void FollowingCommands::ClearEmergencyStop() { (void)control_->SetEmergencyStop(false, ""); }

}  // namespace legd::rpc
