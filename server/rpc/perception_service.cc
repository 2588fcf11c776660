#include "server/rpc/perception_service.h"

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

}  // namespace legd::rpc
