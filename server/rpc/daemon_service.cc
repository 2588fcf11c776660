#include "server/rpc/daemon_service.h"

#include "server/rpc/request_validation.h"

namespace legd {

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
  absl::Status s = rpc::Admit(env_, rpc::Access::kControl, context, rpc::CheckModelPath(request->model_path()));
  if (s.ok()) {
    auto done = models_->ReloadModel(request->model_path());
    s = done.status();
    if (done.ok()) *response = std::move(*done);
  }
  return rpc::Reply(context, s);
}

}  // namespace legd
