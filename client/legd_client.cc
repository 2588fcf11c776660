#include "client/legd_client.h"

#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "base/status_macros.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "proto/grpc_status.h"
#include "proto/status_details.h"

namespace legd::client {

absl::Status FromGrpcStatus(const grpc::Status& status, const std::string& what) {
  if (status.ok()) return absl::OkStatus();
  std::string message = status.error_message();
  if (status.error_code() == grpc::StatusCode::UNAVAILABLE ||
      status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    message = absl::StrCat("daemon unreachable (", message, ")");
  }
  absl::Status out(static_cast<absl::StatusCode>(status.error_code()),
                   absl::StrCat(what, ": ", message));
  // The error details (reason, field violations) as the server sent them.
  legd::FromGrpcStatus(status).ForEachPayload(
      [&out](absl::string_view url, const absl::Cord& bytes) { out.SetPayload(url, bytes); });
  return out;
}

namespace {

ConnectionOptions Plaintext(const std::string& address) {
  ConnectionOptions o;
  o.address = address;
  return o;
}

}  // namespace

LegdClient::LegdClient(const std::string& address, absl::Duration timeout)
    // Plaintext without files cannot fail.
    : LegdClient(address, timeout, *Connect(Plaintext(address))) {}

LegdClient::LegdClient(std::string address, absl::Duration timeout, Connection connection)
    : address_(std::move(address)),
      timeout_(timeout),
      connection_(std::move(connection)),
      daemon_(v1::Daemon::NewStub(connection_.channel)),
      perception_(v1::Perception::NewStub(connection_.channel)),
      following_(v1::Following::NewStub(connection_.channel)) {}

absl::StatusOr<std::unique_ptr<LegdClient>> LegdClient::Create(const ConnectionOptions& options) {
  ASSIGN_OR_RETURN(auto c, Connect(options));
  return std::unique_ptr<LegdClient>(
      new LegdClient(options.address, options.timeout, std::move(c)));
}

std::unique_ptr<grpc::ClientContext> LegdClient::Context(bool unary) const {
  auto ctx = std::make_unique<grpc::ClientContext>();
  if (unary) ctx->set_deadline(absl::ToChronoTime(absl::Now() + timeout_));
  if (!connection_.token.empty()) ctx->AddMetadata("authorization", "Bearer " + connection_.token);
  return ctx;
}

absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> LegdClient::CheckHealth(
    const std::string& service) {
  auto stub = grpc::health::v1::Health::NewStub(connection_.channel);
  auto ctx = Context(true);
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  const grpc::Status s = stub->Check(ctx.get(), req, &resp);
  if (!s.ok()) return FromGrpcStatus(s, absl::StrCat("health check of ", address_));
  return resp.status();
}

template <typename Resp, typename Req, typename Method>
absl::StatusOr<Resp> LegdClient::Call(const char* rpc, Method method, const Req& request) {
  auto ctx = Context(true);
  Resp response;
  const grpc::Status s = method(ctx.get(), request, &response);
  if (!s.ok()) return FromGrpcStatus(s, absl::StrCat(rpc, " on ", address_));
  return response;
}

// The stubs' blocking methods as callables for Call.
#define LEGD_STUB(stub, name) \
  [this](grpc::ClientContext* c, const auto& rq, auto* rs) { return stub->name(c, rq, rs); }

absl::StatusOr<v1::GetStatusResponse> LegdClient::GetStatus() {
  return Call<v1::GetStatusResponse>("GetStatus", LEGD_STUB(daemon_, GetStatus),
                                     v1::GetStatusRequest());
}

absl::StatusOr<v1::TrackFrame> LegdClient::GetTracks(const v1::GetTracksRequest& request) {
  return Call<v1::TrackFrame>("GetTracks", LEGD_STUB(perception_, GetTracks), request);
}

absl::StatusOr<v1::TargetLock> LegdClient::GetTargetLock(v1::CoordinateFrame frame) {
  v1::GetTargetLockRequest req;
  req.set_frame(frame);
  return Call<v1::TargetLock>("GetTargetLock", LEGD_STUB(following_, GetTargetLock), req);
}

absl::StatusOr<v1::RecordingStatus> LegdClient::StartRecording(const std::string& path) {
  v1::StartRecordingRequest req;
  req.set_path(path);
  ASSIGN_OR_RETURN(auto r, Call<v1::StartRecordingResponse>(
                               "StartRecording", LEGD_STUB(daemon_, StartRecording), req));
  return r.recording();
}

absl::StatusOr<v1::RecordingStatus> LegdClient::StopRecording() {
  ASSIGN_OR_RETURN(
      auto r, Call<v1::StopRecordingResponse>("StopRecording", LEGD_STUB(daemon_, StopRecording),
                                              v1::StopRecordingRequest()));
  return r.recording();
}

absl::StatusOr<v1::UpdateConfigResponse> LegdClient::UpdateConfig(
    const v1::UpdateConfigRequest& request) {
  return Call<v1::UpdateConfigResponse>("UpdateConfig", LEGD_STUB(daemon_, UpdateConfig), request);
}

absl::StatusOr<v1::ReloadModelResponse> LegdClient::ReloadModel(const std::string& model_path) {
  v1::ReloadModelRequest req;
  req.set_model_path(model_path);
  return Call<v1::ReloadModelResponse>("ReloadModel", LEGD_STUB(daemon_, ReloadModel), req);
}

absl::StatusOr<v1::TargetLock> LegdClient::LockTarget(uint64_t track_id) {
  v1::LockTargetRequest req;
  req.set_track_id(track_id);
  ASSIGN_OR_RETURN(
      auto r, Call<v1::LockTargetResponse>("LockTarget", LEGD_STUB(following_, LockTarget), req));
  return r.lock();
}

absl::StatusOr<v1::TargetLock> LegdClient::LockNearest() {
  v1::LockTargetRequest req;
  req.set_nearest(true);
  ASSIGN_OR_RETURN(
      auto r, Call<v1::LockTargetResponse>("LockTarget", LEGD_STUB(following_, LockTarget), req));
  return r.lock();
}

absl::StatusOr<v1::TargetLock> LegdClient::ReleaseTarget() {
  ASSIGN_OR_RETURN(
      auto r, Call<v1::ReleaseTargetResponse>("ReleaseTarget", LEGD_STUB(following_, ReleaseTarget),
                                              v1::ReleaseTargetRequest()));
  return r.lock();
}

absl::StatusOr<bool> LegdClient::SetFollowing(bool enabled) {
  v1::SetFollowingRequest req;
  req.set_enabled(enabled);
  ASSIGN_OR_RETURN(auto r, Call<v1::SetFollowingResponse>(
                               "SetFollowing", LEGD_STUB(following_, SetFollowing), req));
  return r.enabled();
}

absl::Status LegdClient::EmergencyStop(const std::string& reason) {
  v1::EmergencyStopRequest req;
  req.set_reason(reason);
  return Call<v1::EmergencyStopResponse>("EmergencyStop", LEGD_STUB(following_, EmergencyStop), req)
      .status();
}

absl::Status LegdClient::ClearEmergencyStop() {
  return Call<v1::ClearEmergencyStopResponse>("ClearEmergencyStop",
                                              LEGD_STUB(following_, ClearEmergencyStop),
                                              v1::ClearEmergencyStopRequest())
      .status();
}

#undef LEGD_STUB

template <typename Msg, typename Open>
absl::Status LegdClient::Watch(const std::string& rpc, Open open,
                               const FrameCallback<Msg>& on_frame, absl::Duration max_duration) {
  auto ctx = Context(false);
  std::unique_ptr<grpc::ClientReader<Msg>> reader = open(ctx.get());
  // The deadline of a watch ends it normally (OK), unlike a call deadline.
  absl::Notification done;
  std::thread timer;
  bool timed_out = false;
  if (max_duration != absl::InfiniteDuration()) {
    timer = std::thread([&] {
      if (!done.WaitForNotificationWithTimeout(max_duration)) {
        timed_out = true;
        ctx->TryCancel();
      }
    });
  }
  Msg frame;
  bool stopped = false;
  while (reader->Read(&frame)) {
    if (!on_frame(frame)) {
      stopped = true;
      ctx->TryCancel();
      break;
    }
  }
  const grpc::Status s = reader->Finish();
  done.Notify();
  if (timer.joinable()) timer.join();
  if (stopped || timed_out) return absl::OkStatus();
  if (s.ok()) return absl::OkStatus();
  return FromGrpcStatus(s, absl::StrCat(rpc, " on ", address_));
}

absl::Status LegdClient::WatchScans(const v1::StreamScansRequest& request,
                                    const FrameCallback<v1::Scan>& on_frame,
                                    absl::Duration max_duration) {
  return Watch<v1::Scan>(
      "StreamScans", [&](grpc::ClientContext* c) { return perception_->StreamScans(c, request); },
      on_frame, max_duration);
}

absl::Status LegdClient::WatchLegClusters(const v1::StreamLegClustersRequest& request,
                                          const FrameCallback<v1::LegClusterFrame>& on_frame,
                                          absl::Duration max_duration) {
  return Watch<v1::LegClusterFrame>(
      "StreamLegClusters",
      [&](grpc::ClientContext* c) { return perception_->StreamLegClusters(c, request); }, on_frame,
      max_duration);
}

absl::Status LegdClient::WatchTracks(const v1::StreamTracksRequest& request,
                                     const FrameCallback<v1::TrackFrame>& on_frame,
                                     absl::Duration max_duration) {
  return Watch<v1::TrackFrame>(
      "StreamTracks", [&](grpc::ClientContext* c) { return perception_->StreamTracks(c, request); },
      on_frame, max_duration);
}

absl::Status LegdClient::WatchTargetLock(const v1::StreamTargetLockRequest& request,
                                         const FrameCallback<v1::TargetLock>& on_frame,
                                         absl::Duration max_duration) {
  return Watch<v1::TargetLock>(
      "StreamTargetLock",
      [&](grpc::ClientContext* c) { return following_->StreamTargetLock(c, request); }, on_frame,
      max_duration);
}

absl::Status LegdClient::WatchVelocitySetpoints(const v1::StreamVelocitySetpointsRequest& request,
                                                const FrameCallback<v1::VelocitySetpoint>& on_frame,
                                                absl::Duration max_duration) {
  return Watch<v1::VelocitySetpoint>(
      "StreamVelocitySetpoints",
      [&](grpc::ClientContext* c) { return following_->StreamVelocitySetpoints(c, request); },
      on_frame, max_duration);
}

}  // namespace legd::client
