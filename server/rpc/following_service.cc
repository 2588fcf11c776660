#include "server/rpc/following_service.h"

#include "server/rpc/request_validation.h"

namespace legd::rpc {

grpc::ServerUnaryReactor* FollowingService::LockTarget(grpc::CallbackServerContext* context,
                                                       const v1::LockTargetRequest* request,
                                                       v1::LockTargetResponse* response) {
  absl::Status s = Admit(env_, Access::kControl, context, absl::OkStatus());
  if (s.ok()) s = commands_.LockTarget(*request);
  if (s.ok())
    *response->mutable_lock() = hub_->TargetLockFrame(control_->Snapshot(), v1::FRAME_SENSOR);
  return Reply(context, s);
}

grpc::ServerUnaryReactor* FollowingService::ReleaseTarget(
    grpc::CallbackServerContext* context, const v1::ReleaseTargetRequest* /*request*/,
    v1::ReleaseTargetResponse* response) {
  const absl::Status s = Admit(env_, Access::kControl, context, absl::OkStatus());
  if (s.ok()) {
    commands_.ReleaseTarget();
    *response->mutable_lock() = hub_->TargetLockFrame(control_->Snapshot(), v1::FRAME_SENSOR);
  }
  return Reply(context, s);
}

grpc::ServerUnaryReactor* FollowingService::GetTargetLock(grpc::CallbackServerContext* context,
                                                          const v1::GetTargetLockRequest* request,
                                                          v1::TargetLock* response) {
  const absl::Status s = Admit(env_, Access::kRead, context, CheckFrame(request->frame()));
  if (s.ok()) *response = hub_->TargetLockFrame(control_->Snapshot(), request->frame());
  return Reply(context, s);
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* FollowingService::StreamTargetLock(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) {
  return StartStream<v1::StreamTargetLockRequest>(
      env_, context, request, &hub_->target_lock(), [](const v1::StreamTargetLockRequest& r) {
        return FramedChoice(r, FrameTransform::Index(r.frame()));
      });
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* FollowingService::StreamVelocitySetpoints(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) {
  return StartStream<v1::StreamVelocitySetpointsRequest>(
      env_, context, request, &hub_->setpoints(), RateChoice<v1::StreamVelocitySetpointsRequest>);
}

grpc::ServerUnaryReactor* FollowingService::SetFollowing(grpc::CallbackServerContext* context,
                                                         const v1::SetFollowingRequest* request,
                                                         v1::SetFollowingResponse* response) {
  const absl::Status s = Admit(env_, Access::kControl, context, absl::OkStatus());
  if (s.ok()) {
    commands_.SetFollowing(*request);
    response->set_enabled(control_->Snapshot().following_enabled);
  }
  return Reply(context, s);
}

grpc::ServerUnaryReactor* FollowingService::EmergencyStop(grpc::CallbackServerContext* context,
                                                          const v1::EmergencyStopRequest* request,
                                                          v1::EmergencyStopResponse* /*response*/) {
  // Stopping is always allowed: no token, no loopback rule.
  return Reply(context, commands_.EmergencyStop(*request));
}

grpc::ServerUnaryReactor* FollowingService::ClearEmergencyStop(
    grpc::CallbackServerContext* context, const v1::ClearEmergencyStopRequest* /*request*/,
    v1::ClearEmergencyStopResponse* /*response*/) {
  const absl::Status s = Admit(env_, Access::kControl, context, absl::OkStatus());
  if (s.ok()) commands_.ClearEmergencyStop();
  return Reply(context, s);
}

}  // namespace legd::rpc
