#include "server/rpc/perception_service.h"

#include "proto/status_details.h"
#include "server/rpc/publish_scans_reactor.h"
#include "server/rpc/request_validation.h"

namespace legd::rpc {

grpc::ServerWriteReactor<grpc::ByteBuffer>* PerceptionService::StreamScans(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) {
  return StartStream<v1::StreamScansRequest>(env_, context, request, &hub_->scans(),
                                             RateChoice<v1::StreamScansRequest>);
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* PerceptionService::StreamLegClusters(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) {
  return StartStream<v1::StreamLegClustersRequest>(
      env_, context, request, &hub_->clusters(), [](const v1::StreamLegClustersRequest& r) {
        return FramedChoice(r, LivePublisher::ClusterVariant(r.frame(), r.legs_only()));
      });
}

grpc::ServerWriteReactor<grpc::ByteBuffer>* PerceptionService::StreamTracks(
    grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) {
  return StartStream<v1::StreamTracksRequest>(
      env_, context, request, &hub_->tracks(), [this](const v1::StreamTracksRequest& r) {
        StreamChoice c = FramedChoice(r, 0);
        if (c.validation.ok()) {
          c.validation = CheckTrackFilter(r.max_range_m(), r.has_region() ? &r.region() : nullptr);
        }
        if (!c.validation.ok()) return c;
        c.lease = [hub = hub_, filter = TrackFilter::Of(r)] { return hub->TrackLease(filter); };
        return c;
      });
}

grpc::ServerUnaryReactor* PerceptionService::GetTracks(grpc::CallbackServerContext* context,
                                                       const v1::GetTracksRequest* request,
                                                       v1::TrackFrame* response) {
  absl::Status s = Admit(env_, Access::kRead, context, CheckGetTracks(*request));
  if (s.ok()) {
    auto frame = hub_->TracksFrame(*request);
    s = frame.status();
    if (frame.ok()) *response = std::move(*frame);
  }
  return Reply(context, s);
}

namespace {

// A PublishScans call refused before it read anything.
class RefusedReader final : public grpc::ServerReadReactor<v1::PublishScansRequest> {
 public:
  explicit RefusedReader(const absl::Status& why) { Finish(ToGrpcStatus(why)); }
  void OnDone() override { delete this; }
};

}  // namespace

grpc::ServerReadReactor<v1::PublishScansRequest>* PerceptionService::PublishScans(
    grpc::CallbackServerContext* context, v1::PublishScansResponse* response) {
  if (absl::Status s = Admit(env_, Access::kControl, context, absl::OkStatus()); !s.ok()) {
    return new RefusedReader(s);
  }
  if (ingest_ == nullptr) {
    return new RefusedReader(
        WithReason(absl::FailedPreconditionError("legd's source takes no scans from clients; start "
                                                 "it with --lidar=ingest:// to feed it"),
                   kReasonNotIngestSource));
  }
  auto ticket = env_.limiter->Acquire(context->peer());
  if (ticket == nullptr) {
    return new RefusedReader(env_.limiter->TooManyStreams());
  }
  auto feed = ingest_->Open(context->peer());
  if (!feed.ok()) {
    // Another client feeds the source (one at a time).
    const bool busy = feed.status().code() == absl::StatusCode::kFailedPrecondition;
    return new RefusedReader(busy ? WithReason(feed.status(), kReasonFeederBusy) : feed.status());
  }
  return new PublishScansReactor(*std::move(feed), std::move(ticket), sensor_frame_id_, env_.clock,
                                 &wall_, response);
}

}  // namespace legd::rpc
