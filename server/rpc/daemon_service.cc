#include "server/rpc/daemon_service.h"

#include "server/rpc/request_validation.h"

namespace legd::rpc {

grpc::ServerUnaryReactor* DaemonService::GetStatus(grpc::CallbackServerContext* context,
                                                   const v1::GetStatusRequest* /*request*/,
                                                   v1::GetStatusResponse* response) {
  const absl::Status s = rpc::Admit(env_, rpc::Access::kRead, context, absl::OkStatus());
  if (s.ok()) *response = status_->GetStatus();
  return rpc::Reply(context, s);
}

grpc::ServerUnaryReactor* DaemonService::ReloadModel(grpc::CallbackServerContext* context,
                                                     const v1::ReloadModelRequest* request,
                                                     v1::ReloadModelResponse* response) {
  absl::Status s =
      rpc::Admit(env_, rpc::Access::kControl, context, rpc::CheckModelPath(request->model_path()));
  if (s.ok()) {
    auto done = models_->ReloadModel(request->model_path());
    s = done.status();
    if (done.ok()) *response = std::move(*done);
  }
  return rpc::Reply(context, s);
}

grpc::ServerUnaryReactor* DaemonService::StartRecording(grpc::CallbackServerContext* context,
                                                        const v1::StartRecordingRequest* request,
                                                        v1::StartRecordingResponse* response) {
  absl::Status s =
      rpc::Admit(env_, rpc::Access::kControl, context, rpc::CheckStartRecording(*request));
  if (s.ok() && recordings_ == nullptr) s = absl::UnimplementedError("this legd does not record");
  if (s.ok()) {
    auto started = recordings_->StartRecording(request->path());
    s = started.status();
    if (started.ok()) *response->mutable_recording() = std::move(*started);
  }
  return rpc::Reply(context, s);
}

grpc::ServerUnaryReactor* DaemonService::StopRecording(grpc::CallbackServerContext* context,
                                                       const v1::StopRecordingRequest* /*request*/,
                                                       v1::StopRecordingResponse* response) {
  absl::Status s = rpc::Admit(env_, rpc::Access::kControl, context, absl::OkStatus());
  if (s.ok() && recordings_ == nullptr) s = absl::UnimplementedError("this legd does not record");
  if (s.ok()) *response->mutable_recording() = recordings_->StopRecording();
  return rpc::Reply(context, s);
}

grpc::ServerUnaryReactor* DaemonService::UpdateConfig(grpc::CallbackServerContext* context,
                                                      const v1::UpdateConfigRequest* request,
                                                      v1::UpdateConfigResponse* response) {
  absl::Status s = rpc::Admit(env_, rpc::Access::kControl, context, absl::OkStatus());
  if (s.ok() && configs_ == nullptr)
    s = absl::UnimplementedError("this legd takes no config updates");
  if (s.ok()) {
    auto done = configs_->UpdateConfig(*request);
    s = done.status();
    if (done.ok()) *response = std::move(*done);
  }
  return rpc::Reply(context, s);
}

}  // namespace legd::rpc
