#include "server/app/scan_loop.h"

#include <algorithm>

#include "server/web/view_frame.h"

namespace legd::app {

void ScanLoop::OnFrame(const ScanFrame& f, size_t index, size_t sensor) {
  // Stamped before the wait for another LiDAR's frame, so the wait ages it.
  // A scan is complete by the time it arrives at the latest: a sensor clock
  // mapped a few milliseconds ahead must not make latencies negative.
  const absl::Time arrived = p_.clock->Now();
  const MonoTime arrival = ArrivalOf(f, p_.clock->Monotonic());
  legd::MutexLock lock(&mu_);
  const absl::Time completed =
      std::min(f.completed_time == absl::InfinitePast() ? arrived : f.completed_time, arrived);
  const pipeline::RigSensor& lidar = p_.rig->sensor(sensor);
  // Several LiDARs share one fixed frame: a pose one source brings (a fed
  // scan's odometry) would put its scans in a frame of its own.
  std::optional<Rigid2> pose = p_.rig->source_poses() ? f.sensor_pose : std::nullopt;
  if (!pose && p_.following != nullptr) {
    // No odometry from the source: the wheels' own, when they have encoders.
    pose = p_.following->OdometryPose(lidar.on_base);
  }
  const bool odometry = pose.has_value();
  // The scan's LiDAR in the tracker's fixed frame.
  const std::optional<Rigid2> fixed = p_.rig->FixedPose(sensor, pose);
  // CLEAR MOT numbers frames: the daemon's count once several sources number their own.
  pipeline::PipelineOutput out =
      p_.processor->Process(f, fixed, p_.rig->size() > 1 ? p_.processor->scans() : index);
  const uint64_t scan_sequence = p_.processor->scans();
  // From here on the people, and the pose with them, are the reference's;
  // without odometry there is no odometry frame to give (FRAME_ODOM is then
  // each frame's own, as with one LiDAR).
  const std::optional<Rigid2> lidar_pose = odometry ? fixed : std::nullopt;
  const std::optional<Rigid2> reference_pose = p_.rig->ToReference(sensor, fixed, &out.people);
  // The frame handed on carries the reference's pose: `f` itself when that
  // is the pose it came with (one LiDAR, no wheel odometry added), else a
  // copy, so the scan is not copied on every frame.
  const ScanFrame* handed = &f;
  ScanFrame with_pose;
  if (p_.rig->size() > 1 || f.sensor_pose.has_value() != odometry) {
    with_pose = f;
    with_pose.sensor_pose = odometry ? reference_pose : std::nullopt;
    handed = &with_pose;
  }
  const ScanFrame& frame = *handed;
  if (lidar.name.empty()) {
    p_.publisher->OnScan(frame.scan, scan_sequence, frame.scan.sequence, frame.sensor_pose, out,
                         completed);
  } else {
    const rpc::LivePublisher::ScanOrigin origin{lidar.name, lidar.frame_id, lidar.on_base,
                                                lidar_pose};
    p_.publisher->OnScan(frame.scan, scan_sequence, frame.scan.sequence, frame.sensor_pose, out,
                         completed, &origin);
  }
  if (p_.following != nullptr) p_.following->OnScan(frame, out, scan_sequence, arrival, sensor);
  PublishView(frame, out, scan_sequence, absl::ToDoubleSeconds(p_.clock->Now() - completed),
              sensor);
}

void ScanLoop::PublishView(const ScanFrame& frame, const pipeline::PipelineOutput& out,
                           uint64_t scan_sequence, double latency_s, size_t sensor) {
  view_latency_.Add(latency_s);
  if (p_.rig->size() > 1) {
    latest_.resize(p_.rig->size());
    latest_[sensor] = LatestScan{frame.scan, scan_sequence};
  }
  if (p_.web == nullptr || p_.following == nullptr || !p_.web->WantsFrame()) return;
  web::ViewInputs in;
  in.scan = &frame.scan;
  in.scan_sequence = scan_sequence;
  in.sensor_pose = frame.sensor_pose;
  in.out = &out;
  // As LivePublisher names a LiDAR (OnFrame): by its name when it has one.
  const pipeline::RigSensor& lidar = p_.rig->sensor(sensor);
  if (!lidar.name.empty()) {
    in.sensor = lidar.name;
    in.scan_frame_id = lidar.frame_id;
  }
  if (p_.rig->size() > 1) {
    // The reference is the base: every LiDAR's points at its own mount.
    in.scan_on_base = lidar.on_base;
    for (size_t k = 0; k < latest_.size(); ++k) {
      const pipeline::RigSensor& other = p_.rig->sensor(k);
      if (k != sensor && latest_[k]) {
        in.other_scans.push_back({&latest_[k]->scan, latest_[k]->scan_sequence, other.on_base,
                                  other.name, other.frame_id});
      }
    }
  }
  in.lock = p_.following->Snapshot();
  in.setpoint = p_.following->LastSent();
  in.scan_rate_hz = p_.processor->scan_rate_hz();
  in.latency_p50_ms = 1000 * view_latency_.Quantile(0.5);
  in.latency_p99_ms = 1000 * view_latency_.Quantile(0.99);
  for (const auto& t : p_.publisher->Stats()) in.dropped_frames += t.dropped;
  for (const auto& c : p_.components->Snapshot()) in.components.push_back(c.ToProto());
  if (p_.processor->mot_running().ground_truth > 0) in.mot = p_.processor->mot_running();
  in.token_required = p_.token_required;
  p_.web->Publish(web::BuildViewFrame(in, *p_.view_frames, following_config_));
}

void ScanLoop::Reconfigure(const v1::DaemonConfig& config) {
  legd::MutexLock lock(&mu_);
  p_.processor->UpdateConfig(config.perception(), config.tracker());
  if (p_.following != nullptr) p_.following->UpdateConfig(config.following());
  following_config_ = config.following();
}

}  // namespace legd::app
