#pragma once

#include <string>

#include "absl/status/status.h"
#include "legd/v1/daemon.pb.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"
#include "legd/v1/streams.pb.h"

namespace legd::rpc {

// Checks of request fields; INVALID_ARGUMENT naming the field otherwise.
// Pure, so the fuzzer and the unit tests reach them without a server.

// [0, kMaxRateHz]; NaN and infinities are not rates.
inline constexpr double kMaxRateHz = 1000;
absl::Status CheckMaxRate(double max_rate_hz);

// One of the CoordinateFrame values (proto3 enums accept unknown numbers).
absl::Status CheckFrame(int frame);

// track_id non-zero, or nearest true; one of them set.
absl::Status CheckLockTarget(const v1::LockTargetRequest& request);

inline constexpr size_t kMaxReasonBytes = 256;
absl::Status CheckEmergencyStop(const v1::EmergencyStopRequest& request);

// ReloadModelRequest.model_path: at most kMaxPathBytes, no control
// characters (NUL among them).
inline constexpr size_t kMaxPathBytes = 4096;
absl::Status CheckModelPath(const std::string& path);

// StartRecordingRequest.path: as a model path, absolute and ending in .mcap.
absl::Status CheckStartRecording(const v1::StartRecordingRequest& request);

// frame a CoordinateFrame, then CheckTrackFilter.
inline constexpr double kMaxTrackRangeM = 1000;
absl::Status CheckGetTracks(const v1::GetTracksRequest& request);
// A tracks filter (GetTracks, StreamTracks): max_range_m in [0,
// kMaxTrackRangeM]; `region` (null: unset) with each bound finite within
// +-kMaxTrackRangeM and each minimum below its maximum.
absl::Status CheckTrackFilter(double max_range_m, const v1::TrackRegion* region);

// A client's free text fit for one log line: at most kMaxReasonBytes,
// control characters replaced (no forged log lines).
std::string LogSafeReason(const std::string& text);

}  // namespace legd::rpc
