#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"
#include "drivers/source/scan_source.h"
#include "drivers/source/source_registry.h"
#include "legd/v1/config.pb.h"
#include "server/app/following_runner.h"
#include "server/app/scan_loop.h"
#include "server/app/scan_processor.h"
#include "server/daemon/component_registry.h"
#include "server/foxglove/foxglove_server.h"
#include "server/metrics/prometheus/metrics_http_server.h"
#include "server/metrics/prometheus/prometheus_registry.h"
#include "server/pipeline/sensor_rig.h"
#include "server/recording/frame_recorder.h"
#include "server/recording/mcap_recorder.h"
#include "server/rpc/auth_policy.h"
#include "server/rpc/config_control_interface.h"
#include "server/rpc/daemon_service.h"
#include "server/rpc/following_service.h"
#include "server/rpc/grpc_server.h"
#include "server/rpc/live_publisher.h"
#include "server/rpc/model_control_interface.h"
#include "server/rpc/perception_service.h"
#include "server/rpc/recording_control_interface.h"
#include "server/rpc/status_provider_interface.h"
#include "server/rpc/stream_limiter.h"
#include "server/web/latency_window.h"
#include "server/web/web_server.h"

namespace legd::app {

// The running daemon: builds its parts from the config, starts them in order
// and stops them in reverse. main() only parses flags, calls Start, waits for
// a signal and calls Stop.
class LegdApp final : public rpc::StatusProviderInterface,
                      public rpc::ModelControlInterface,
                      public rpc::RecordingControlInterface,
                      public rpc::ConfigControlInterface {
 public:
  // Starts metrics, then gRPC, then marks the daemon SERVING. A port that
  // cannot be bound is UNAVAILABLE naming it. `motion_alive`, if set, hears
  // each turn of the motion loop (FollowingRunner::Start).
  static absl::StatusOr<std::unique_ptr<LegdApp>> Start(
      const v1::DaemonConfig& config, const std::string& config_file, const Clock* clock,
      std::function<void(MonoTime)> motion_alive = nullptr);
  ~LegdApp() override;

  // Health to NOT_SERVING, then (later: motors to zero, sources stopped), then
  // the gRPC server shut down within the configured deadline. Idempotent.
  void Stop();

  v1::GetStatusResponse GetStatus() const override;
  // Daemon.ReloadModel: the scan processor's swap, logged.
  absl::StatusOr<v1::ReloadModelResponse> ReloadModel(const std::string& path) override;
  // Daemon.StartRecording / StopRecording: the frame recorder with the
  // config's recording settings at another path.
  absl::StatusOr<v1::RecordingStatus> StartRecording(const std::string& path) override;
  v1::RecordingStatus StopRecording() override;
  // Daemon.UpdateConfig: merged and checked (MergeConfigUpdate), then the
  // pipeline's and following's parts applied between two scans at once,
  // logged and shown in GetStatus. Updates run one at a time.
  absl::StatusOr<v1::UpdateConfigResponse> UpdateConfig(
      const v1::UpdateConfigRequest& request) override;

  // One line for the heartbeat.
  std::string HeartbeatLine() const;

  const std::string& grpc_listen_address() const { return grpc_listen_address_; }
  const std::string& metrics_listen_address() const { return metrics_listen_address_; }
  // "" when the live view is off.
  const std::string& web_listen_address() const { return web_listen_address_; }
  // "" when the Foxglove connection is off.
  const std::string& foxglove_listen_address() const { return foxglove_listen_address_; }

 private:
  LegdApp(const v1::DaemonConfig& config, std::string config_file, const Clock* clock,
          rpc::AuthPolicy auth);
  void RegisterBuildMetrics();
  absl::Status StartSource();
  absl::Status StartFollowing();
  absl::Status StartWeb();  // then StartFoxglove
  absl::Status StartFoxglove();
  // LiDAR k's source.
  absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> CreateSource(
      const source::SourceRegistry& kinds, const v1::SensorConfig& sensor, size_t k,
      source::SourceSharing* sharing);
  // The door of the LiDAR fed by clients (ingest://), and its frame; null
  // and robot.sensor_frame_id when none is.
  source::ScanIngestInterface* IngestDoor() const;
  std::string IngestFrameId() const;

  const v1::DaemonConfig config_;
  const std::string config_file_;
  const Clock* clock_;
  const absl::Time start_time_;
  const MonoTime start_mono_;  // uptime: a wall-clock step does not change it
  metrics::PrometheusRegistry metrics_;
  daemon::ComponentRegistry components_;
  const rpc::AuthPolicy auth_;
  rpc::StreamLimiter limiter_;
  rpc::LivePublisher publisher_;
  const rpc::FrameTransform view_frames_;
  recording::McapRecorder recorder_;
  recording::FrameRecorder frame_recorder_;
  // The Foxglove connection's own feeds (fed while a client is connected).
  recording::ChannelFeeds foxglove_feeds_;
  // Declared before grpc_, so they outlive the server that calls them.
  std::unique_ptr<rpc::DaemonService> daemon_service_;
  std::unique_ptr<rpc::PerceptionService> perception_service_;
  std::unique_ptr<rpc::FollowingService> following_service_;
  std::unique_ptr<metrics::MetricsHttpServer> metrics_http_;
  // The Perception service's health follows the LiDARs: SERVING only while
  // every source is RUNNING (delivering). Set from the sources' threads;
  // `health_` is the server once it serves, until it stops.
  legd::Mutex health_mu_;
  std::map<std::string, v1::ComponentState> source_states_ ABSL_GUARDED_BY(health_mu_);
  rpc::GrpcServer* health_ ABSL_GUARDED_BY(health_mu_) = nullptr;
  bool perception_up_ ABSL_GUARDED_BY(health_mu_) = false;  // as last set
  std::unique_ptr<rpc::GrpcServer> grpc_;
  std::unique_ptr<ScanProcessor> processor_;
  std::unique_ptr<FollowingRunner> following_;
  std::function<void(MonoTime)> motion_alive_;  // for following_
  // Before source_: the scan thread publishes to it.
  std::unique_ptr<web::WebServer> web_;
  std::unique_ptr<foxglove_ws::FoxgloveServer> foxglove_;
  std::unique_ptr<ScanLoop> scan_loop_;  // before sources_: their threads run it
  std::unique_ptr<pipeline::SensorRig> rig_;
  // One per LiDAR, by the rig's index.
  std::vector<std::unique_ptr<source::ScanSourceInterface>> sources_;
  // Copied at start so status and heartbeat never touch a server being stopped.
  std::string grpc_listen_address_;
  std::string metrics_listen_address_;
  std::string web_listen_address_;
  std::string foxglove_listen_address_;
  bool stopped_ = false;
  // The effective config as UpdateConfig left it (config_ is the start's).
  mutable legd::Mutex config_mu_;
  v1::DaemonConfig effective_ ABSL_GUARDED_BY(config_mu_);
  uint64_t config_updates_ ABSL_GUARDED_BY(config_mu_) = 0;
  absl::Time last_update_time_ ABSL_GUARDED_BY(config_mu_) = absl::InfinitePast();
  std::vector<std::string> last_update_paths_ ABSL_GUARDED_BY(config_mu_);

  void NoteSourceState(const std::string& component, v1::ComponentState state)
      ABSL_LOCKS_EXCLUDED(health_mu_);
  bool PerceptionUpLocked() const ABSL_SHARED_LOCKS_REQUIRED(health_mu_);
};

}  // namespace legd::app
