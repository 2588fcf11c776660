#pragma once

#include "legd/v1/following_service.grpc.pb.h"
#include "server/rpc/call_guard.h"
#include "server/rpc/following_commands.h"
#include "server/rpc/following_control_interface.h"
#include "server/rpc/live_publisher.h"

namespace legd::rpc {

// The callback service with its streams as raw methods: they write frames
// their topic serialised once (call_guard.h StartStream).
using FollowingBase = v1::Following::WithRawCallbackMethod_StreamTargetLock<
    v1::Following::WithRawCallbackMethod_StreamVelocitySetpoints<v1::Following::CallbackService>>;

// legd.v1.Following over the callback API. Control RPCs act at once and
// answer with the resulting lock; streams are publish-hub subscribers.
class FollowingService final : public FollowingBase {
 public:
  FollowingService(LivePublisher* hub, FollowingControlInterface* control, const CallEnv& env)
      : hub_(hub), control_(control), commands_(control), env_(env) {}

  grpc::ServerUnaryReactor* LockTarget(grpc::CallbackServerContext* context,
                                       const v1::LockTargetRequest* request,
                                       v1::LockTargetResponse* response) override;
  grpc::ServerUnaryReactor* ReleaseTarget(grpc::CallbackServerContext* context,
                                          const v1::ReleaseTargetRequest* request,
                                          v1::ReleaseTargetResponse* response) override;
  grpc::ServerUnaryReactor* GetTargetLock(grpc::CallbackServerContext* context,
                                          const v1::GetTargetLockRequest* request,
                                          v1::TargetLock* response) override;
  // Requests: StreamTargetLockRequest, StreamVelocitySetpointsRequest.
  grpc::ServerWriteReactor<grpc::ByteBuffer>* StreamTargetLock(
      grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) override;
  grpc::ServerWriteReactor<grpc::ByteBuffer>* StreamVelocitySetpoints(
      grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) override;
  grpc::ServerUnaryReactor* SetFollowing(grpc::CallbackServerContext* context,
                                         const v1::SetFollowingRequest* request,
                                         v1::SetFollowingResponse* response) override;
  grpc::ServerUnaryReactor* EmergencyStop(grpc::CallbackServerContext* context,
                                          const v1::EmergencyStopRequest* request,
                                          v1::EmergencyStopResponse* response) override;
  grpc::ServerUnaryReactor* ClearEmergencyStop(grpc::CallbackServerContext* context,
                                               const v1::ClearEmergencyStopRequest* request,
                                               v1::ClearEmergencyStopResponse* response) override;

 private:
  LivePublisher* const hub_;
  FollowingControlInterface* const control_;
  FollowingCommands commands_;
  const CallEnv env_;
};

}  // namespace legd::rpc
