#include "server/rpc/call_guard.h"

#include "base/status_macros.h"

namespace legd::rpc {

std::optional<absl::string_view> AuthorizationOf(const grpc::CallbackServerContext* context) {
  const auto& md = context->client_metadata();
  auto it = md.find("authorization");
  if (it == md.end()) return std::nullopt;
  return absl::string_view(it->second.data(), it->second.size());
}

absl::Status Admit(const CallEnv& env, Access access, const grpc::CallbackServerContext* context,
                   const absl::Status& validation) {
  // Authorization first: an unauthorised caller learns nothing about the
  // request's validity.
  RETURN_IF_ERROR(env.auth->Check(access, context->peer(), AuthorizationOf(context)));
  return validation;
}

grpc::ServerUnaryReactor* Reply(grpc::CallbackServerContext* context, const absl::Status& status) {
  auto* reactor = context->DefaultReactor();
  reactor->Finish(ToGrpcStatus(status));
  return reactor;
}

}  // namespace legd::rpc
