#include "drivers/r2000/pfsdp_reply.h"

#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd::r2000 {

const char* PfsdpErrorName(int code) {
  switch (code) {
    case kPfsdpSuccess:
      return "success";
    case kPfsdpUnknownArgument:
      return "unknown argument";
    case kPfsdpUnknownParameter:
      return "unknown parameter";
    case kPfsdpInvalidHandle:
      return "invalid handle";
    case kPfsdpArgumentMissing:
      return "required argument missing";
    case kPfsdpInvalidValue:
      return "invalid value";
    case kPfsdpOutOfRange:
      return "value out of range";
    case kPfsdpReadOnly:
      return "parameter is read-only";
    case kPfsdpOutOfMemory:
      return "insufficient memory";
    case kPfsdpInUse:
      return "resource in use";
    case kPfsdpInternal:
      return "internal device error";
    default:
      return "unknown error";
  }
}

absl::Status PfsdpErrorStatus(absl::string_view command, int code, absl::string_view text) {
  const std::string msg = absl::StrCat("r2000 ", command, ": device error ", code, " (",
                                       PfsdpErrorName(code), "): ", text);
  switch (code) {
    case kPfsdpUnknownArgument:
    case kPfsdpUnknownParameter:
    case kPfsdpArgumentMissing:
    case kPfsdpInvalidValue:
      return absl::InvalidArgumentError(msg);
    case kPfsdpOutOfRange:
      return absl::OutOfRangeError(msg);
    case kPfsdpReadOnly:
      return absl::PermissionDeniedError(msg);
    case kPfsdpInvalidHandle:
      return absl::FailedPreconditionError(msg);
    case kPfsdpOutOfMemory:
    case kPfsdpInUse:
      return absl::ResourceExhaustedError(msg);
    default:
      return absl::InternalError(msg);
  }
}

absl::StatusOr<nlohmann::json> ParsePfsdpReply(absl::string_view command, int http_status,
                                               absl::string_view body) {
  if (http_status != 200) {
    const std::string msg = absl::StrCat("r2000 ", command, ": HTTP ", http_status);
    // 404: the firmware does not know the command; 400/403/405: we sent
    // something the device refuses. Neither improves by retrying.
    if (http_status == 404) return absl::UnimplementedError(msg);
    if (http_status >= 400 && http_status < 500) return absl::InvalidArgumentError(msg);
    return absl::UnavailableError(msg);
  }
  nlohmann::json reply = nlohmann::json::parse(body.begin(), body.end(), nullptr, false);
  if (reply.is_discarded() || !reply.is_object()) {
    return absl::DataLossError(
        absl::StrCat("r2000 ", command, ": reply is not a JSON object: ", body.substr(0, 80)));
  }
  const auto code = reply.find("error_code");
  if (code == reply.end() || !code->is_number_integer()) {
    return absl::DataLossError(
        absl::StrCat("r2000 ", command, ": reply has no integer error_code"));
  }
  const auto text = reply.find("error_text");
  const std::string error_text =
      text != reply.end() && text->is_string() ? text->get<std::string>() : "";
  const int c = code->get<int>();
  if (c != kPfsdpSuccess) return PfsdpErrorStatus(command, c, error_text);
  if (error_text != "success") {
    return absl::DataLossError(
        absl::StrCat("r2000 ", command, ": error_code 0 with error_text \"", error_text, "\""));
  }
  return reply;
}

absl::StatusOr<std::string> ReplyString(const nlohmann::json& reply, const std::string& key) {
  const auto it = reply.find(key);
  if (it == reply.end())
    return absl::NotFoundError(absl::StrCat("r2000 reply has no \"", key, "\""));
  if (it->is_string()) return it->get<std::string>();
  if (it->is_array()) {
    std::string out;
    for (const auto& v : *it) {
      if (!out.empty()) out += ',';
      out += v.is_string() ? v.get<std::string>() : v.dump();
    }
    return out;
  }
  return it->dump();
}

absl::StatusOr<double> ReplyNumber(const nlohmann::json& reply, const std::string& key) {
  const auto it = reply.find(key);
  if (it == reply.end())
    return absl::NotFoundError(absl::StrCat("r2000 reply has no \"", key, "\""));
  double v;
  if (it->is_number()) {
    v = it->get<double>();
  } else if (!(it->is_string() && absl::SimpleAtod(it->get<std::string>(), &v))) {
    // Some firmware sends numbers as strings; anything else is no number.
    return absl::DataLossError(
        absl::StrCat("r2000 reply \"", key, "\" is not a number: ", it->dump()));
  }
  // SimpleAtod reads "nan" and "inf": no device value is either.
  if (!std::isfinite(v)) {
    return absl::DataLossError(
        absl::StrCat("r2000 reply \"", key, "\" is not a finite number: ", it->dump()));
  }
  return v;
}

absl::StatusOr<int64_t> ReplyInteger(const nlohmann::json& reply, const std::string& key,
                                     int64_t lo, int64_t hi) {
  ASSIGN_OR_RETURN(auto v, ReplyNumber(reply, key));
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v)) {
    return absl::DataLossError(absl::StrCat("r2000 reply \"", key, "\" = ", reply.find(key)->dump(),
                                            " is not a whole number in ", lo, "..", hi));
  }
  return static_cast<int64_t>(v);
}

}  // namespace legd::r2000
