#include "server/rpc/perception_service.h"

#include "server/rpc/publish_scans_reactor.h"
#include "server/rpc/request_validation.h"

namespace legd::rpc {

grpc::ServerWriteReactor<v1::Scan>* PerceptionService::StreamScans(
    grpc::CallbackServerContext* context, const v1::StreamScansRequest* request) {
  return StartStream(env_, context, CheckMaxRate(request->max_rate_hz()), &hub_->scans(), 0,
                     request->max_rate_hz());
}

grpc::ServerWriteReactor<v1::LegClusterFrame>* PerceptionService::StreamLegClusters(
    grpc::CallbackServerContext* context, const v1::StreamLegClustersRequest* request) {
  absl::Status valid = CheckMaxRate(request->max_rate_hz());
  if (valid.ok()) valid = CheckFrame(request->frame());
  return StartStream(env_, context, valid, &hub_->clusters(),
                     LivePublisher::ClusterVariant(request->frame(), request->legs_only()),
                     request->max_rate_hz());
}

grpc::ServerWriteReactor<v1::TrackFrame>* PerceptionService::StreamTracks(
    grpc::CallbackServerContext* context, const v1::StreamTracksRequest* request) {
  absl::Status valid = CheckMaxRate(request->max_rate_hz());
  if (valid.ok()) valid = CheckFrame(request->frame());
  return StartStream(env_, context, valid, &hub_->tracks(), FrameTransform::Index(request->frame()),
                     request->max_rate_hz());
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
    return new RefusedReader(absl::FailedPreconditionError(
        "legd's source takes no scans from clients; start it with --lidar=ingest:// to feed it"));
  }
  auto ticket = env_.limiter->Acquire(context->peer());
  if (ticket == nullptr) {
    return new RefusedReader(absl::ResourceExhaustedError(
        absl::StrCat("too many streams on this connection (server.max_streams_per_connection = ",
                     env_.limiter->max_per_connection(), ")")));
  }
  auto feed = ingest_->Open(context->peer());
  if (!feed.ok()) return new RefusedReader(feed.status());
  return new PublishScansReactor(*std::move(feed), std::move(ticket), sensor_frame_id_, env_.clock, &wall_, response);
}

}  // namespace legd::rpc
