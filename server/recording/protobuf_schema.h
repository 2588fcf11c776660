#pragma once

#include <string>

#include "google/protobuf/descriptor.h"

namespace legd::recording {

// A protobuf message type as MCAP's "protobuf" schema encoding wants it: a
// serialized google.protobuf.FileDescriptorSet holding the type's file and
// every file it imports, each after the files it depends on, so a reader
// (Foxglove, @mcap/core, protobufjs) builds the type with nothing else.
std::string FileDescriptorSetOf(const google::protobuf::Descriptor* type);

}  // namespace legd::recording
