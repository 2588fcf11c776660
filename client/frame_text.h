#pragma once

#include <string>

#include "google/protobuf/message.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"

namespace legd::client {

// One human-readable line per streamed frame, as `legctl watch` prints it.
std::string FormatFrame(const v1::Scan& scan);
std::string FormatFrame(const v1::LegClusterFrame& frame);
std::string FormatFrame(const v1::TrackFrame& frame);
std::string FormatFrame(const v1::TargetLock& lock);
std::string FormatFrame(const v1::VelocitySetpoint& setpoint);

// One line of JSON (proto3 mapping, field names as in the .proto, every
// field printed), for `legctl watch --json`.
std::string FrameJson(const google::protobuf::Message& frame);

}  // namespace legd::client
