#pragma once

#include <string>

#include "google/protobuf/message.h"

namespace legd {

// A message as legd prints it in JSON (legctl --json, the live view's
// frames): the proto JSON mapping with the field names as written in the
// .proto files and every scalar present, zeros and empty lists included, so
// a reader never has to know the defaults. Empty when the message cannot
// be printed (a string field that is not UTF-8).
std::string ProtoJson(const google::protobuf::Message& message);

}  // namespace legd
