#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/scan_frame.h"
#include "legd/v1/perception_service.pb.h"

namespace legd::source {

// Limits of a scan legd takes as a message (a client's, fed through
// Perception.PublishScans, or one replayed from a recording).
inline constexpr size_t kMaxIngestBeams = 100000;
inline constexpr double kMaxIngestRangeM = 1000;
inline constexpr double kMaxIngestScanDurationS = 1;
inline constexpr double kMinIngestIncrementRad = 1e-5;
inline constexpr double kMaxIngestPoseM = 1e5;
inline constexpr double kMaxIngestYawRad = 100;

// The frame legd runs for one scan message (a PublishScans request, or a
// recorded Scan with its odometry pose), received at
// `received_wall` / `received` (its arrival, what the motion rule ages it
// by). INVALID_ARGUMENT naming the field for a scan legd cannot use: no
// beams or too many, non-finite angles, an increment below 1e-5 rad or
// negative (beams run counter-clockwise), a fan wider than a turn,
// bad range bounds, intensities not one per beam, another sensor's
// frame_id, a pose beyond 100 km or 100 rad (or NaN). Pure, so the fuzzer
// reaches it.
absl::StatusOr<ScanFrame> ScanFrameFromMessage(const v1::PublishScansRequest& request,
                                               absl::string_view sensor_frame_id,
                                               absl::Time received_wall, MonoTime received);

}  // namespace legd::source
