#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "client/connection_options.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "legd/v1/daemon.grpc.pb.h"
#include "legd/v1/following_service.grpc.pb.h"
#include "legd/v1/perception_service.grpc.pb.h"

namespace legd::client {

// The client library for legd, used by legctl and the tests: blocking
// calls with a deadline and the token attached, streams delivered to a
// callback. Failures are absl::Status values whose message names the RPC
// and the address, never a crash. Thread-compatible; streams may run on
// several threads at once.
class LegdClient {
 public:
  // Plaintext, no token: the common local case.
  LegdClient(const std::string& address, absl::Duration timeout);
  static absl::StatusOr<std::unique_ptr<LegdClient>> Create(const ConnectionOptions& options);

  // grpc.health.v1 Check for `service` ("" = the whole daemon).
  absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> CheckHealth(
      const std::string& service = "");
  absl::StatusOr<v1::GetStatusResponse> GetStatus();
  // Snapshots: the people after the latest scan, the lock now.
  absl::StatusOr<v1::TrackFrame> GetTracks(const v1::GetTracksRequest& request);
  absl::StatusOr<v1::TargetLock> GetTargetLock(v1::CoordinateFrame frame);

  // Control.
  // The classifier's model swapped between scans (empty: its file again).
  absl::StatusOr<v1::ReloadModelResponse> ReloadModel(const std::string& model_path);
  absl::StatusOr<v1::UpdateConfigResponse> UpdateConfig(const v1::UpdateConfigRequest& request);
  // Recording to PATH.mcap (absolute), and its end.
  absl::StatusOr<v1::RecordingStatus> StartRecording(const std::string& path);
  absl::StatusOr<v1::RecordingStatus> StopRecording();
  absl::StatusOr<v1::TargetLock> LockTarget(uint64_t track_id);
  absl::StatusOr<v1::TargetLock> LockNearest();
  absl::StatusOr<v1::TargetLock> ReleaseTarget();
  absl::StatusOr<bool> SetFollowing(bool enabled);
  absl::Status EmergencyStop(const std::string& reason);
  absl::Status ClearEmergencyStop();

  // Streams: `on_frame` runs for every frame until it returns false (the
  // stream is then cancelled and OK returned), the stream ends, or
  // `max_duration` passes (OK). The status is the stream's end otherwise.
  template <typename Msg>
  using FrameCallback = std::function<bool(const Msg&)>;
  absl::Status WatchScans(const v1::StreamScansRequest& request,
                          const FrameCallback<v1::Scan>& on_frame,
                          absl::Duration max_duration = absl::InfiniteDuration());
  absl::Status WatchLegClusters(const v1::StreamLegClustersRequest& request,
                                const FrameCallback<v1::LegClusterFrame>& on_frame,
                                absl::Duration max_duration = absl::InfiniteDuration());
  absl::Status WatchTracks(const v1::StreamTracksRequest& request,
                           const FrameCallback<v1::TrackFrame>& on_frame,
                           absl::Duration max_duration = absl::InfiniteDuration());
  absl::Status WatchTargetLock(const v1::StreamTargetLockRequest& request,
                               const FrameCallback<v1::TargetLock>& on_frame,
                               absl::Duration max_duration = absl::InfiniteDuration());
  absl::Status WatchVelocitySetpoints(const v1::StreamVelocitySetpointsRequest& request,
                                      const FrameCallback<v1::VelocitySetpoint>& on_frame,
                                      absl::Duration max_duration = absl::InfiniteDuration());

  const std::string& address() const { return address_; }

 private:
  LegdClient(std::string address, absl::Duration timeout, Connection connection);
  // A context with the deadline (unary) and the token.
  std::unique_ptr<grpc::ClientContext> Context(bool unary) const;
  template <typename Resp, typename Req, typename Method>
  absl::StatusOr<Resp> Call(const char* rpc, Method method, const Req& request);
  template <typename Msg, typename Open>
  absl::Status Watch(const std::string& rpc, Open open, const FrameCallback<Msg>& on_frame,
                     absl::Duration max_duration);

  std::string address_;
  absl::Duration timeout_;
  Connection connection_;
  std::unique_ptr<v1::Daemon::Stub> daemon_;
  std::unique_ptr<v1::Perception::Stub> perception_;
  std::unique_ptr<v1::Following::Stub> following_;
};

// Maps a gRPC status onto absl (the codes are numerically equal), adding the
// RPC and address so the message stands on its own.
absl::Status FromGrpcStatus(const grpc::Status& status, const std::string& what);

}  // namespace legd::client
