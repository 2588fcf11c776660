#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "grpcpp/server_context.h"
#include "grpcpp/support/server_callback.h"
#include "base/clock.h"
#include "server/rpc/auth_policy.h"
#include "server/rpc/grpc_status.h"
#include "server/rpc/stream_limiter.h"
#include "server/rpc/topic.h"
#include "server/rpc/topic_writer.h"

namespace legd::rpc {

// What every handler needs besides its own service: who may call, how many
// streams a connection may hold, and the time.
struct CallEnv {
  const AuthPolicy* auth;
  StreamLimiter* limiter;
  const Clock* clock;
};

// The request's `authorization` metadata, if present.
std::optional<absl::string_view> AuthorizationOf(const grpc::CallbackServerContext* context);

// Authorization for `access`, then `validation` (the request's field checks).
absl::Status Admit(const CallEnv& env, Access access, const grpc::CallbackServerContext* context,
                   const absl::Status& validation);

// Finishes a unary call with `status`.
grpc::ServerUnaryReactor* Reply(grpc::CallbackServerContext* context, const absl::Status& status);

// A stream refused before it started: finishes with the error at once.
template <typename Msg>
class RefusedStream final : public grpc::ServerWriteReactor<Msg> {
 public:
  explicit RefusedStream(const absl::Status& why) { this->Finish(ToGrpcStatus(why)); }
  void OnDone() override { delete this; }
};

// The body of every streaming handler: admit the call, take a stream slot
// of the connection, subscribe a latest-wins writer to `topic`.
template <typename Msg>
grpc::ServerWriteReactor<Msg>* StartStream(const CallEnv& env, grpc::CallbackServerContext* context,
                                           const absl::Status& validation, Topic<Msg>* topic,
                                           int variant, double max_rate_hz) {
  if (absl::Status s = Admit(env, Access::kRead, context, validation); !s.ok()) {
    return new RefusedStream<Msg>(s);
  }
  auto ticket = env.limiter->Acquire(context->peer());
  if (ticket == nullptr) {
    return new RefusedStream<Msg>(absl::ResourceExhaustedError(
        absl::StrCat("too many streams on this connection (server.max_streams_per_connection = ",
                     env.limiter->max_per_connection(), ")")));
  }
  return TopicWriter<Msg>::Start(topic, variant, max_rate_hz, std::move(ticket), env.clock);
}

}  // namespace legd::rpc
