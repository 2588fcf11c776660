#pragma once

#include <string>

#include "drivers/source/scan_source.h"
#include "legd/v1/perception_service.grpc.pb.h"
#include "server/rpc/call_guard.h"
#include "server/rpc/live_publisher.h"

namespace legd::rpc {

// The callback service with its streams as raw methods: they write frames
// their topic serialised once (call_guard.h StartStream).
using PerceptionBase = v1::Perception::WithRawCallbackMethod_StreamScans<
    v1::Perception::WithRawCallbackMethod_StreamLegClusters<
        v1::Perception::WithRawCallbackMethod_StreamTracks<v1::Perception::CallbackService>>>;

// legd.v1.Perception over the callback API: each stream a latest-wins
// subscriber of the publish hub.
class PerceptionService final : public PerceptionBase {
 public:
  // `ingest` is the source's door for PublishScans (null: the source takes
  // no client scans); `sensor_frame_id` the frame fed scans must be in.
  PerceptionService(LivePublisher* hub, const CallEnv& env,
                    source::ScanIngestInterface* ingest = nullptr,
                    std::string sensor_frame_id = "laser")
      : hub_(hub),
        env_(env),
        ingest_(ingest),
        sensor_frame_id_(std::move(sensor_frame_id)),
        wall_(*env.clock) {}

  // Requests: StreamScansRequest, StreamLegClustersRequest, StreamTracksRequest.
  grpc::ServerWriteReactor<grpc::ByteBuffer>* StreamScans(grpc::CallbackServerContext* context,
                                                          const grpc::ByteBuffer* request) override;
  grpc::ServerWriteReactor<grpc::ByteBuffer>* StreamLegClusters(
      grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) override;
  grpc::ServerWriteReactor<grpc::ByteBuffer>* StreamTracks(
      grpc::CallbackServerContext* context, const grpc::ByteBuffer* request) override;
  grpc::ServerUnaryReactor* GetTracks(grpc::CallbackServerContext* context,
                                      const v1::GetTracksRequest* request,
                                      v1::TrackFrame* response) override;
  grpc::ServerReadReactor<v1::PublishScansRequest>* PublishScans(
      grpc::CallbackServerContext* context, v1::PublishScansResponse* response) override;

 private:
  LivePublisher* const hub_;
  const CallEnv env_;
  source::ScanIngestInterface* const ingest_;
  const std::string sensor_frame_id_;
  const SteadyWallTime wall_;  // dates undated fed scans
};

}  // namespace legd::rpc
