#include "proto/config_rules.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "google/protobuf/descriptor.h"
#include "legd/v1/field_rules.pb.h"

namespace legd {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

absl::Status Invalid(const std::string& path, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", what));
}

absl::Status CheckNumber(const std::string& path, double value, const v1::FieldRules& rules) {
  if (std::isnan(value)) return Invalid(path, "NaN is not allowed");
  if (rules.has_min()) {
    const bool below = rules.min_exclusive() ? value <= rules.min() : value < rules.min();
    if (below) {
      return Invalid(path, absl::StrCat(value, " is below the minimum ", rules.min(),
                                        rules.min_exclusive() ? " (exclusive)" : ""));
    }
  }
  if (rules.has_max()) {
    const bool above = rules.max_exclusive() ? value >= rules.max() : value > rules.max();
    if (above) {
      return Invalid(path, absl::StrCat(value, " is above the maximum ", rules.max(),
                                        rules.max_exclusive() ? " (exclusive)" : ""));
    }
  }
  if (std::isinf(value)) return Invalid(path, "infinity is not allowed");
  return absl::OkStatus();
}

double NumberValue(const Message& m, const Reflection& r, const FieldDescriptor& f, int index) {
  const bool repeated = f.is_repeated();
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      return repeated ? r.GetRepeatedInt32(m, &f, index) : r.GetInt32(m, &f);
    case FieldDescriptor::CPPTYPE_INT64:
      return static_cast<double>(repeated ? r.GetRepeatedInt64(m, &f, index) : r.GetInt64(m, &f));
    case FieldDescriptor::CPPTYPE_UINT32:
      return repeated ? r.GetRepeatedUInt32(m, &f, index) : r.GetUInt32(m, &f);
    case FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(repeated ? r.GetRepeatedUInt64(m, &f, index) : r.GetUInt64(m, &f));
    case FieldDescriptor::CPPTYPE_FLOAT:
      return repeated ? r.GetRepeatedFloat(m, &f, index) : r.GetFloat(m, &f);
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return repeated ? r.GetRepeatedDouble(m, &f, index) : r.GetDouble(m, &f);
    default:
      return 0;
  }
}

bool IsNumber(const FieldDescriptor& f) {
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64:
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64:
    case FieldDescriptor::CPPTYPE_FLOAT:
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return true;
    default:
      return false;
  }
}

absl::Status CheckElement(const Message& m, const FieldDescriptor& f, int index,
                          const std::string& path);

absl::Status ValidateMessage(const Message& m, const std::string& prefix) {
  const auto* d = m.GetDescriptor();
  const Reflection& r = *m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor& f = *d->field(i);
    const std::string path = prefix.empty() ? f.name() : absl::StrCat(prefix, ".", f.name());
    if (f.is_repeated()) {
      const int n = r.FieldSize(m, &f);
      for (int k = 0; k < n; ++k) {
        RETURN_IF_ERROR(CheckElement(m, f, k, absl::StrCat(path, "[", k, "]")));
      }
      continue;
    }
    // Of a oneof only the member that is set counts.
    if (f.real_containing_oneof() != nullptr && !r.HasField(m, &f)) continue;
    // Unset sub-messages are all-defaults; they are validated too, through
    // GetMessage's default instance.
    RETURN_IF_ERROR(CheckElement(m, f, -1, path));
  }
  return absl::OkStatus();
}

absl::Status CheckElement(const Message& m, const FieldDescriptor& f, int index,
                          const std::string& path) {
  const Reflection& r = *m.GetReflection();
  const bool repeated = index >= 0;
  if (f.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
    const Message& sub = repeated ? r.GetRepeatedMessage(m, &f, index) : r.GetMessage(m, &f);
    return ValidateMessage(sub, path);
  }
  const v1::FieldRules& rules = f.options().GetExtension(v1::rules);
  if (IsNumber(f)) return CheckNumber(path, NumberValue(m, r, f, index), rules);
  if (f.cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
    const std::string value = repeated ? r.GetRepeatedString(m, &f, index) : r.GetString(m, &f);
    if (rules.nonempty() && value.empty()) return Invalid(path, "must not be empty");
    if (rules.address()) {
      if (auto parsed = ParseHostPort(value); !parsed.ok()) {
        return Invalid(path, std::string(parsed.status().message()));
      }
    }
    if (rules.host()) {
      if (auto parsed = ParseHostMaybePort(value); !parsed.ok()) {
        return Invalid(path, std::string(parsed.status().message()));
      }
    }
  }
  if (f.cpp_type() == FieldDescriptor::CPPTYPE_ENUM && rules.specified()) {
    const int value = repeated ? r.GetRepeatedEnumValue(m, &f, index) : r.GetEnumValue(m, &f);
    if (value == 0) return Invalid(path, "must be set to a value other than UNSPECIFIED");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateConfig(const Message& message) { return ValidateMessage(message, ""); }

void MaterializeDefaults(Message* message) {
  const auto* d = message->GetDescriptor();
  const Reflection& r = *message->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    // Of a oneof only the member that is set is filled in; the others stay unset.
    if (f->real_containing_oneof() != nullptr && !r.HasField(*message, f)) continue;
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      MaterializeDefaults(r.MutableMessage(message, f));
      continue;
    }
    if (!f->has_presence() || r.HasField(*message, f)) continue;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_INT32:
        r.SetInt32(message, f, f->default_value_int32());
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        r.SetInt64(message, f, f->default_value_int64());
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        r.SetUInt32(message, f, f->default_value_uint32());
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        r.SetUInt64(message, f, f->default_value_uint64());
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        r.SetFloat(message, f, f->default_value_float());
        break;
      case FieldDescriptor::CPPTYPE_DOUBLE:
        r.SetDouble(message, f, f->default_value_double());
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        r.SetBool(message, f, f->default_value_bool());
        break;
      case FieldDescriptor::CPPTYPE_ENUM:
        r.SetEnum(message, f, f->default_value_enum());
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        r.SetString(message, f, f->default_value_string());
        break;
      case FieldDescriptor::CPPTYPE_MESSAGE:
        break;
    }
  }
}

}  // namespace legd
