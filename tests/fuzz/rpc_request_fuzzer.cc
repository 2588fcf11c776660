// libFuzzer target: wire bytes as each request message the API accepts,
// then the request checks every handler runs before acting.

#include <cmath>
#include <cstdint>
#include <string>

#include "drivers/source/scan_message.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"
#include "server/rpc/request_validation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int n = static_cast<int>(size);
  legd::v1::LockTargetRequest lock;
  if (lock.ParseFromArray(data, n)) (void)legd::rpc::CheckLockTarget(lock);
  legd::v1::EmergencyStopRequest stop;
  if (stop.ParseFromArray(data, n)) (void)legd::rpc::CheckEmergencyStop(stop);
  legd::v1::StreamLegClustersRequest clusters;
  if (clusters.ParseFromArray(data, n)) {
    (void)legd::rpc::CheckMaxRate(clusters.max_rate_hz());
    (void)legd::rpc::CheckFrame(clusters.frame());
  }
  legd::v1::StreamTargetLockRequest target;
  if (target.ParseFromArray(data, n)) {
    (void)legd::rpc::CheckMaxRate(target.max_rate_hz());
    (void)legd::rpc::CheckFrame(target.frame());
  }
  legd::v1::GetTracksRequest tracks;
  if (tracks.ParseFromArray(data, n)) (void)legd::rpc::CheckGetTracks(tracks);
  (void)legd::rpc::CheckModelPath(std::string(reinterpret_cast<const char*>(data), size));
  legd::v1::StartRecordingRequest record;
  if (record.ParseFromArray(data, n)) (void)legd::rpc::CheckStartRecording(record);
  legd::v1::PublishScansRequest scan;
  if (scan.ParseFromArray(data, n)) {
    // A scan that passes the checks must be one the pipeline can take.
    auto frame =
        legd::source::ScanFrameFromMessage(scan, "laser", absl::UnixEpoch(), legd::MonoTime());
    if (frame.ok() &&
        (frame->scan.ranges_m.empty() || !std::isfinite(frame->scan.angle_increment_rad) ||
         (!frame->scan.intensities.empty() &&
          frame->scan.intensities.size() != frame->scan.ranges_m.size()))) {
      __builtin_trap();
    }
  }
  return 0;
}
