#pragma once

#include "legd/v1/perception_service.grpc.pb.h"
#include <string>

#include "drivers/source/scan_source.h"
#include "server/rpc/call_guard.h"
#include "server/rpc/live_publisher.h"

namespace legd::rpc {

// legd.v1.Perception over the callback API: each stream a latest-wins
// subscriber of the publish hub.
class PerceptionService final : public v1::Perception::CallbackService {
 public:
  // `ingest` is the source's door for PublishScans (null: the source takes
  // no client scans); `sensor_frame_id` the frame fed scans must be in.
  PerceptionService(LivePublisher* hub, const CallEnv& env, ScanIngestInterface* ingest = nullptr,
                    std::string sensor_frame_id = "laser")
      : hub_(hub), env_(env), ingest_(ingest), sensor_frame_id_(std::move(sensor_frame_id)), wall_(*env.clock) {}

  grpc::ServerWriteReactor<v1::Scan>* StreamScans(grpc::CallbackServerContext* context,
                                                  const v1::StreamScansRequest* request) override;
  grpc::ServerWriteReactor<v1::LegClusterFrame>* StreamLegClusters(
      grpc::CallbackServerContext* context, const v1::StreamLegClustersRequest* request) override;
  grpc::ServerWriteReactor<v1::TrackFrame>* StreamTracks(grpc::CallbackServerContext* context,
                                                         const v1::StreamTracksRequest* request) override;
  grpc::ServerReadReactor<v1::PublishScansRequest>* PublishScans(grpc::CallbackServerContext* context,
                                                                 v1::PublishScansResponse* response) override;

 private:
  LivePublisher* const hub_;
  const CallEnv env_;
  ScanIngestInterface* const ingest_;
  const std::string sensor_frame_id_;
  const SteadyWallTime wall_;  // dates undated fed scans
};

}  // namespace legd::rpc
