#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"

namespace legd {

// Parses text-format protobuf strictly into `message`: an unknown field, a
// bad enum value or a syntax error fails with "SOURCE:LINE:COLUMN: what".
// `source` names the input in messages (a file path, "<flags>").
absl::Status ParseTextConfig(absl::string_view text, absl::string_view source,
                             google::protobuf::Message* message);

// Reads a file and parses it as above. A missing or unreadable file is
// NOT_FOUND / PERMISSION_DENIED naming the path.
absl::Status LoadTextConfigFile(const std::string& path, google::protobuf::Message* message);

}  // namespace legd
