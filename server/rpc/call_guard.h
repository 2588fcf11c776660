#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/clock.h"
#include "grpcpp/server_context.h"
#include "grpcpp/support/server_callback.h"
#include "proto/grpc_status.h"
#include "server/rpc/auth_policy.h"
#include "server/rpc/request_validation.h"
#include "server/rpc/stream_limiter.h"
#include "server/rpc/topic.h"
#include "server/rpc/topic_writer.h"
#include "server/rpc/variant_lease.h"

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
class RefusedStream final : public grpc::ServerWriteReactor<grpc::ByteBuffer> {
 public:
  explicit RefusedStream(const absl::Status& why) { this->Finish(ToGrpcStatus(why)); }
  void OnDone() override { delete this; }
};

// What a streaming request asks for, once its fields are checked.
struct StreamChoice {
  absl::Status validation;  // the request's field checks
  int variant = 0;          // Topic variant
  double max_rate_hz = 0;
  // A variant taken only once the call is admitted and has its stream slot
  // (a leased one, TrackFilterSet), so a refused call holds none: the
  // variant and what keeps it for the stream's life. Unset: `variant`.
  std::function<absl::StatusOr<VariantLease>()> lease = nullptr;
};

// A stream that takes only a rate.
template <typename Request>
StreamChoice RateChoice(const Request& r) {
  return {CheckMaxRate(r.max_rate_hz()), 0, r.max_rate_hz()};
}

// A stream in a coordinate frame: rate and frame checked, `variant` the
// topic's for the request.
template <typename Request>
StreamChoice FramedChoice(const Request& r, int variant) {
  absl::Status valid = CheckMaxRate(r.max_rate_hz());
  if (valid.ok()) valid = CheckFrame(r.frame());
  return {valid, variant, r.max_rate_hz()};
}

// The request of a raw method, parsed; INVALID_ARGUMENT when it is not one.
template <typename Request>
absl::Status ParseRequest(const grpc::ByteBuffer& raw, Request* request) {
  grpc::ByteBuffer copy(raw);  // Deserialize consumes its buffer
  if (!grpc::SerializationTraits<Request>::Deserialize(&copy, request).ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("the request is not a ", Request::descriptor()->full_name()));
  }
  return absl::OkStatus();
}

// The body of every streaming handler. The streams are the services' raw
// methods (frames go out serialised once by their topic, TopicFrame), so
// the request arrives as bytes: parse it, let `choose` check it, admit the
// call, take a stream slot of the connection, subscribe a latest-wins writer
// to `topic`.
template <typename Request, typename Msg, typename Choose>
grpc::ServerWriteReactor<grpc::ByteBuffer>* StartStream(const CallEnv& env,
                                                        grpc::CallbackServerContext* context,
                                                        const grpc::ByteBuffer* raw_request,
                                                        Topic<Msg>* topic, Choose choose) {
  Request request;
  const absl::Status parsed = ParseRequest(*raw_request, &request);
  const StreamChoice c = parsed.ok() ? choose(request) : StreamChoice{parsed};
  if (absl::Status s = Admit(env, Access::kRead, context, c.validation); !s.ok()) {
    return new RefusedStream(s);
  }
  auto ticket = env.limiter->Acquire(context->peer());
  if (ticket == nullptr) {
    return new RefusedStream(env.limiter->TooManyStreams());
  }
  int variant = c.variant;
  std::shared_ptr<const void> hold;
  if (c.lease) {
    auto leased = c.lease();
    if (!leased.ok()) return new RefusedStream(leased.status());
    variant = leased->variant;
    hold = std::move(leased->hold);
  }
  return TopicWriter<Msg>::Start(topic, variant, c.max_rate_hz, std::move(ticket), env.clock,
                                 std::move(hold));
}

}  // namespace legd::rpc
