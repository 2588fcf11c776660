#pragma once

#include "legd/v1/daemon.grpc.pb.h"
#include "server/rpc/call_guard.h"
#include "server/rpc/config_control_interface.h"
#include "server/rpc/model_control_interface.h"
#include "server/rpc/recording_control_interface.h"
#include "server/rpc/status_provider_interface.h"

namespace legd::rpc {

// legd.v1.Daemon over the callback API.
class DaemonService final : public v1::Daemon::CallbackService {
 public:
  // `recordings` null: the recording RPCs are UNIMPLEMENTED; `configs`
  // null: UpdateConfig is.
  DaemonService(const StatusProviderInterface* status, ModelControlInterface* models,
                const rpc::CallEnv& env, RecordingControlInterface* recordings = nullptr,
                ConfigControlInterface* configs = nullptr)
      : status_(status), models_(models), recordings_(recordings), configs_(configs), env_(env) {}

  grpc::ServerUnaryReactor* GetStatus(grpc::CallbackServerContext* context,
                                      const v1::GetStatusRequest* request,
                                      v1::GetStatusResponse* response) override;
  grpc::ServerUnaryReactor* ReloadModel(grpc::CallbackServerContext* context,
                                        const v1::ReloadModelRequest* request,
                                        v1::ReloadModelResponse* response) override;
  grpc::ServerUnaryReactor* StartRecording(grpc::CallbackServerContext* context,
                                           const v1::StartRecordingRequest* request,
                                           v1::StartRecordingResponse* response) override;
  grpc::ServerUnaryReactor* StopRecording(grpc::CallbackServerContext* context,
                                          const v1::StopRecordingRequest* request,
                                          v1::StopRecordingResponse* response) override;
  grpc::ServerUnaryReactor* UpdateConfig(grpc::CallbackServerContext* context,
                                         const v1::UpdateConfigRequest* request,
                                         v1::UpdateConfigResponse* response) override;

 private:
  const StatusProviderInterface* status_;
  ModelControlInterface* models_;
  RecordingControlInterface* recordings_;
  ConfigControlInterface* configs_;
  const rpc::CallEnv env_;
};

}  // namespace legd::rpc
