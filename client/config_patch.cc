#include "client/config_patch.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "google/protobuf/text_format.h"
#include "google/protobuf/util/field_mask_util.h"

namespace legd::client {
namespace {

using google::protobuf::util::FieldMaskUtil;

bool IsFieldPath(const std::string& path) {
  return !path.empty() &&
         FieldMaskUtil::GetFieldDescriptors(v1::DaemonConfig::descriptor(), path, nullptr);
}

// "a.b.c" and "v" as the text "a { b { c: v } }".
std::string Nested(const std::vector<std::string>& parts, const std::string& value) {
  std::string text = absl::StrCat(parts.back(), ": ", value);
  for (size_t i = parts.size() - 1; i-- > 0;) text = absl::StrCat(parts[i], " { ", text, " }");
  return text;
}

bool ParseInto(const std::string& text, v1::DaemonConfig* patch) {
  google::protobuf::TextFormat::Parser parser;
  parser.AllowPartialMessage(true);
  v1::DaemonConfig one;
  if (!parser.ParseFromString(text, &one)) return false;
  patch->MergeFrom(one);
  return true;
}

std::string Quoted(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

}  // namespace

absl::StatusOr<v1::UpdateConfigRequest> ParseConfigAssignments(
    const std::vector<std::string>& assignments) {
  if (assignments.empty())
    return absl::InvalidArgumentError(
        "config set: give PATH=VALUE (e.g. following.controller.max_linear_mps=0.8)");
  v1::UpdateConfigRequest request;
  for (const std::string& a : assignments) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos) {
      return absl::InvalidArgumentError(absl::StrCat("config set: '", a, "' is not PATH=VALUE"));
    }
    const std::string path = a.substr(0, eq);
    const std::string value = a.substr(eq + 1);
    if (!IsFieldPath(path)) {
      return absl::InvalidArgumentError(
          absl::StrCat("config set: '", path, "' is not a field of legd.v1.DaemonConfig"));
    }
    const std::vector<std::string> parts = absl::StrSplit(path, '.');
    // As given (numbers, booleans, enum names, quoted strings), else as a
    // string: a plain word for a string field needs no quotes.
    if (!ParseInto(Nested(parts, value), request.mutable_config()) &&
        !ParseInto(Nested(parts, Quoted(value)), request.mutable_config())) {
      return absl::InvalidArgumentError(
          absl::StrCat("config set: '", value, "' is not a value for ", path));
    }
    request.mutable_update_mask()->add_paths(path);
  }
  return request;
}

absl::StatusOr<std::string> ConfigText(const v1::DaemonConfig& config, const std::string& path) {
  v1::DaemonConfig shown = config;
  if (!path.empty()) {
    if (!IsFieldPath(path)) {
      return absl::InvalidArgumentError(
          absl::StrCat("config get: '", path, "' is not a field of legd.v1.DaemonConfig"));
    }
    google::protobuf::FieldMask one;
    one.add_paths(path);
    FieldMaskUtil::TrimMessage(one, &shown);
  }
  std::string text;
  google::protobuf::TextFormat::PrintToString(shown, &text);
  return text;
}

}  // namespace legd::client
