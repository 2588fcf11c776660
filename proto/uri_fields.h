#pragma once

#include <map>
#include <set>
#include <string>

#include "absl/status/status.h"
#include "google/protobuf/message.h"

namespace legd {

// Sets `message`'s fields from a URI's "?key=value" parameters, each key a
// field's name: "true"/"false" for booleans, decimal numbers, an enum by
// its value's name without the enum's prefix or by its last word, any case
// ("tcp" for R2000_TRANSPORT_TCP, "a" or "cola_a" for SICK_DIALECT_COLA_A).
// Only the types are checked here; ranges are the schema's rules, checked
// with the rest of the config. INVALID_ARGUMENT naming the key for an
// unknown key (listing the known ones), a key in `not_keys` (fields the
// URI's path sets), a value of the wrong type, or a repeated or message
// field.
absl::Status SetFieldsFromUriParams(const std::string& scheme,
                                    const std::map<std::string, std::string>& params,
                                    const std::set<std::string>& not_keys,
                                    google::protobuf::Message* message);

}  // namespace legd
