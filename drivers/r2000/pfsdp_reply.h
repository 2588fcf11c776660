#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "nlohmann/json.hpp"

namespace legd::r2000 {

// The sensor's command error codes (device-protocols.md §A2), sent with
// HTTP 200 in the JSON body's "error_code".
enum PfsdpError : int {
  kPfsdpSuccess = 0,
  kPfsdpUnknownArgument = 100,
  kPfsdpUnknownParameter = 110,
  kPfsdpInvalidHandle = 120,
  kPfsdpArgumentMissing = 130,
  kPfsdpInvalidValue = 200,
  kPfsdpOutOfRange = 210,
  kPfsdpReadOnly = 220,
  kPfsdpOutOfMemory = 230,
  kPfsdpInUse = 240,
  kPfsdpInternal = 333,
};

// A short name for a code ("value out of range"), "unknown error" otherwise.
const char* PfsdpErrorName(int code);

// The absl::Status for a device error: the code picks the canonical status
// (out of range → OUT_OF_RANGE, read-only → PERMISSION_DENIED, invalid
// handle → FAILED_PRECONDITION, no free handle → RESOURCE_EXHAUSTED, ...)
// and the message names the command, the device code and its text.
absl::Status PfsdpErrorStatus(absl::string_view command, int code, absl::string_view text);

// Checks one command reply: HTTP status 200, a JSON object body, and
// error_code 0 with error_text "success". Returns the object.
absl::StatusOr<nlohmann::json> ParsePfsdpReply(absl::string_view command, int http_status,
                                               absl::string_view body);

// A reply value as text: strings as they are, numbers printed, arrays
// joined with ','; nullopt-like "" with NOT_FOUND when the key is missing.
absl::StatusOr<std::string> ReplyString(const nlohmann::json& reply, const std::string& key);
// A finite number (a JSON number, or a string holding one): DATA_LOSS for
// anything else, "nan" and "inf" included.
absl::StatusOr<double> ReplyNumber(const nlohmann::json& reply, const std::string& key);
// A whole number in [lo, hi]: DATA_LOSS otherwise (a port, a version).
absl::StatusOr<int64_t> ReplyInteger(const nlohmann::json& reply, const std::string& key,
                                     int64_t lo, int64_t hi);

}  // namespace legd::r2000
