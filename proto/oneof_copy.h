#pragma once

#include <string>

#include "absl/status/status.h"
#include "google/protobuf/message.h"

namespace legd {

// Copies the set member of the oneof `oneof` of `from` into the oneof of the
// same name of `to`, by field number (a member of `to` set before is
// cleared; none set in `from` leaves none set). For two messages that carry
// the same oneof, such as SourceConfig and SensorConfig's `lidar`.
// INTERNAL when `to` has no member of that number and message type (the two
// oneofs drifted apart: a programming error).
absl::Status CopyOneof(const google::protobuf::Message& from, const std::string& oneof,
                       google::protobuf::Message* to);

// OK when the oneofs `oneof` of message types `a` and `b` have the same
// members: numbers, names and message types. INTERNAL naming the first
// difference.
absl::Status SameOneof(const google::protobuf::Descriptor& a, const google::protobuf::Descriptor& b,
                       const std::string& oneof);

}  // namespace legd
