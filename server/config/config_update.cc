#include "server/config/config_update.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "google/protobuf/text_format.h"
#include "google/protobuf/util/field_mask_util.h"
#include "google/protobuf/util/message_differencer.h"
#include "proto/config_rules.h"
#include "proto/status_details.h"
#include "server/config/config_loader.h"

namespace legd::config {
namespace {

using google::protobuf::util::FieldMaskUtil;

// The subtrees that may change while legd runs.
constexpr const char* kRuntime[] = {
    "following",
    "tracker",
    "perception.segmentation",
    "perception.shadow_filter",
    "perception.detection_angle_increment_rad",
};

// Inside those, the fields fixed at start, and why.
struct Fixed {
  const char* path;
  const char* why;
};
constexpr Fixed kFixed[] = {
    {"following.controller.setpoint_timeout_scan_periods",
     "the motion guard takes it when the motion loop starts"},
    {"following.controller.track_width_m",
     "the wheel odometry takes it when the motion loop starts"},
    {"following.enabled_on_start", "it is read at start only (SetFollowing switches following)"},
    {"following.lock.lock_on_start", "it is read at start only (LockTarget locks)"},
    {"tracker.leg_acceleration_noise_mps2", "each track's filter takes it when the track starts"},
    {"tracker.leg_measurement_noise_m", "each track's filter takes it when the track starts"},
    {"tracker.person_acceleration_noise_mps2",
     "each track's filter takes it when the track starts"},
    {"tracker.person_measurement_noise_m", "each track's filter takes it when the track starts"},
    {"tracker.map_resolution_m", "the local map is made at start"},
    {"tracker.map_size_m", "the local map is made at start"},
    {"tracker.map_hit_log_odds", "the local map is made at start"},
    {"tracker.map_free_log_odds", "the local map is made at start"},
    {"tracker.map_clamp_log_odds", "the local map is made at start"},
};

bool Within(const std::string& path, const std::string& tree) {
  return path == tree || absl::StartsWith(path, tree + ".");
}

absl::Status CheckPath(const std::string& path) {
  if (path.empty()) return FieldError("update_mask", "update_mask: an empty path");
  if (!FieldMaskUtil::GetFieldDescriptors(v1::DaemonConfig::descriptor(), path, nullptr)) {
    return FieldError("update_mask", absl::StrCat("update_mask: '", path,
                                                  "' is not a field of legd.v1.DaemonConfig"));
  }
  for (const char* tree : kRuntime) {
    if (Within(path, tree)) return absl::OkStatus();
  }
  return FieldError(
      "update_mask",
      absl::StrCat("update_mask: ", path, " cannot change while legd runs (what can: ",
                   absl::StrJoin(kRuntime, ", "), "); restart legd with it"));
}

// Whether `a` and `b` agree at `path` (everything else trimmed away).
bool SameAt(const v1::DaemonConfig& a, const v1::DaemonConfig& b, const std::string& path) {
  google::protobuf::FieldMask one;
  one.add_paths(path);
  v1::DaemonConfig ta = a;
  v1::DaemonConfig tb = b;
  FieldMaskUtil::TrimMessage(one, &ta);
  FieldMaskUtil::TrimMessage(one, &tb);
  return google::protobuf::util::MessageDifferencer::Equals(ta, tb);
}

// "config.<path>" from a start-up check's message "path: why".
std::string FieldOfRuleError(absl::string_view message) {
  const size_t colon = message.find(':');
  const absl::string_view field =
      colon == absl::string_view::npos ? message : message.substr(0, colon);
  if (field.empty() || field.find(' ') != absl::string_view::npos) return "config";
  return absl::StrCat("config.", field);
}

}  // namespace

absl::StatusOr<ConfigUpdate> MergeConfigUpdate(const v1::DaemonConfig& running,
                                               const v1::DaemonConfig& patch,
                                               const google::protobuf::FieldMask& mask) {
  if (mask.paths().empty())
    return FieldError("update_mask", "update_mask: name at least one field to change");
  ConfigUpdate update;
  for (const std::string& path : mask.paths()) {
    RETURN_IF_ERROR(CheckPath(path));
  }
  google::protobuf::FieldMask canonical;
  FieldMaskUtil::ToCanonicalForm(mask, &canonical);
  update.paths.assign(canonical.paths().begin(), canonical.paths().end());

  update.config = running;
  FieldMaskUtil::MergeOptions options;
  options.set_replace_repeated_fields(true);
  FieldMaskUtil::MergeMessageTo(patch, canonical, options, &update.config);
  // A named field left unset goes back to its default, shown as such.
  MaterializeDefaults(&update.config);

  for (const Fixed& fixed : kFixed) {
    if (!SameAt(update.config, running, fixed.path)) {
      return FieldError(absl::StrCat("config.", fixed.path),
                        absl::StrCat(fixed.path, " cannot change while legd runs (", fixed.why,
                                     "); restart legd with it"));
    }
  }
  if (absl::Status s = CheckDaemonConfig(update.config); !s.ok()) {
    return FieldError(FieldOfRuleError(s.message()), absl::StrCat("invalid config: ", s.message()));
  }
  return update;
}

std::string ValueText(const v1::DaemonConfig& config, const std::string& path) {
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  if (!FieldMaskUtil::GetFieldDescriptors(v1::DaemonConfig::descriptor(), path, &fields) ||
      fields.empty())
    return "?";
  const google::protobuf::Message* m = &config;
  for (size_t i = 0; i + 1 < fields.size(); ++i) {
    if (fields[i]->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE ||
        fields[i]->is_repeated()) {
      return "?";
    }
    m = &m->GetReflection()->GetMessage(*m, fields[i]);
  }
  google::protobuf::TextFormat::Printer printer;
  printer.SetSingleLineMode(true);
  std::string text;
  if (fields.back()->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE &&
      !fields.back()->is_repeated()) {
    printer.PrintToString(m->GetReflection()->GetMessage(*m, fields.back()), &text);
    return absl::StrCat("{ ", text, "}");
  }
  printer.PrintFieldValueToString(*m, fields.back(), -1, &text);
  return text;
}

}  // namespace legd::config
