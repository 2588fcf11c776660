#pragma once

#include "legd/v1/perception_service.grpc.pb.h"
#include "server/rpc/call_guard.h"
#include "server/rpc/live_publisher.h"

namespace legd::rpc {

// legd.v1.Perception over the callback API: each stream a latest-wins
// subscriber of the publish hub.
class PerceptionService final : public v1::Perception::CallbackService {
 public:
  PerceptionService(LivePublisher* hub, const CallEnv& env) : hub_(hub), env_(env) {}

  grpc::ServerWriteReactor<v1::Scan>* StreamScans(grpc::CallbackServerContext* context,
                                                  const v1::StreamScansRequest* request) override;
  grpc::ServerWriteReactor<v1::LegClusterFrame>* StreamLegClusters(
      grpc::CallbackServerContext* context, const v1::StreamLegClustersRequest* request) override;
  grpc::ServerWriteReactor<v1::TrackFrame>* StreamTracks(grpc::CallbackServerContext* context,
                                                         const v1::StreamTracksRequest* request) override;

 private:
  LivePublisher* const hub_;
  const CallEnv env_;
};

}  // namespace legd::rpc
