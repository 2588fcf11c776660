#include "server/rpc/daemon_service.h"

namespace legd {

grpc::ServerUnaryReactor* DaemonService::GetStatus(grpc::CallbackServerContext* context,
                                                   const v1::GetStatusRequest* /*request*/,
                                                   v1::GetStatusResponse* response) {
  const absl::Status s = rpc::Admit(env_, rpc::Access::kRead, context, absl::OkStatus());
  if (s.ok()) *response = status_->GetStatus();
  return rpc::Reply(context, s);
}

}  // namespace legd
