#include "proto/uri_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "google/protobuf/descriptor.h"

namespace legd {
namespace {

using google::protobuf::EnumDescriptor;
using google::protobuf::EnumValueDescriptor;
using google::protobuf::FieldDescriptor;

// R2000_TRANSPORT_TCP of enum R2000Transport: "tcp" (and the full name);
// SICK_DIALECT_COLA_A: "cola_a" and its last word "a".
bool EnumNameMatches(const EnumValueDescriptor& v, const std::string& wanted) {
  const std::string name = absl::AsciiStrToLower(v.name());
  const std::string want = absl::AsciiStrToLower(wanted);
  if (want.empty()) return false;
  if (name == want) return true;
  if (name.size() > want.size() &&
      name.compare(name.size() - want.size(), want.size(), want) == 0 &&
      name[name.size() - want.size() - 1] == '_') {
    return true;
  }
  return false;
}

const EnumValueDescriptor* FindEnumValue(const EnumDescriptor& e, const std::string& text) {
  const EnumValueDescriptor* found = nullptr;
  for (int i = 0; i < e.value_count(); ++i) {
    const EnumValueDescriptor* v = e.value(i);
    if (v->number() == 0 || !EnumNameMatches(*v, text)) continue;
    if (found != nullptr) return nullptr;  // ambiguous
    found = v;
  }
  return found;
}

std::string EnumChoices(const EnumDescriptor& e) {
  std::vector<std::string> out;
  for (int i = 0; i < e.value_count(); ++i) {
    if (e.value(i)->number() == 0) continue;
    const std::string name = absl::AsciiStrToLower(e.value(i)->name());
    out.push_back(name.substr(name.rfind('_') + 1));
  }
  return absl::StrJoin(out, ", ");
}

absl::Status SetOne(const FieldDescriptor& f, const std::string& key, const std::string& value,
                    google::protobuf::Message* m) {
  const auto* r = m->GetReflection();
  const auto bad = [&](absl::string_view want) {
    return absl::InvalidArgumentError(absl::StrCat(key, "=", value, " must be ", want));
  };
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_BOOL:
      if (value == "true")
        r->SetBool(m, &f, true);
      else if (value == "false")
        r->SetBool(m, &f, false);
      else
        return bad("true or false");
      return absl::OkStatus();
    case FieldDescriptor::CPPTYPE_INT32: {
      int32_t v;
      if (!absl::SimpleAtoi(value, &v)) return bad("an integer");
      r->SetInt32(m, &f, v);
      return absl::OkStatus();
    }
    case FieldDescriptor::CPPTYPE_INT64: {
      int64_t v;
      if (!absl::SimpleAtoi(value, &v)) return bad("an integer");
      r->SetInt64(m, &f, v);
      return absl::OkStatus();
    }
    case FieldDescriptor::CPPTYPE_UINT32: {
      uint32_t v;
      if (value.find('-') != std::string::npos || !absl::SimpleAtoi(value, &v))
        return bad("an integer >= 0");
      r->SetUInt32(m, &f, v);
      return absl::OkStatus();
    }
    case FieldDescriptor::CPPTYPE_UINT64: {
      uint64_t v;
      if (value.find('-') != std::string::npos || !absl::SimpleAtoi(value, &v))
        return bad("an integer >= 0");
      r->SetUInt64(m, &f, v);
      return absl::OkStatus();
    }
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: {
      double v;
      if (!absl::SimpleAtod(value, &v) || !std::isfinite(v)) return bad("a finite number");
      if (f.cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE)
        r->SetDouble(m, &f, v);
      else
        r->SetFloat(m, &f, static_cast<float>(v));
      return absl::OkStatus();
    }
    case FieldDescriptor::CPPTYPE_STRING:
      r->SetString(m, &f, value);
      return absl::OkStatus();
    case FieldDescriptor::CPPTYPE_ENUM: {
      const EnumValueDescriptor* v = FindEnumValue(*f.enum_type(), value);
      if (v == nullptr) return bad(absl::StrCat("one of ", EnumChoices(*f.enum_type())));
      r->SetEnum(m, &f, v);
      return absl::OkStatus();
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
  return absl::InvalidArgumentError(absl::StrCat(key, " cannot be set in a URI"));
}

}  // namespace

absl::Status SetFieldsFromUriParams(const std::string& scheme,
                                    const std::map<std::string, std::string>& params,
                                    const std::set<std::string>& not_keys,
                                    google::protobuf::Message* message) {
  const auto* d = message->GetDescriptor();
  for (const auto& [key, value] : params) {
    const FieldDescriptor* f = d->FindFieldByName(key);
    if (f == nullptr || not_keys.count(key) > 0 || f->is_repeated() ||
        f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      std::vector<std::string> known;
      for (int i = 0; i < d->field_count(); ++i) {
        const FieldDescriptor* k = d->field(i);
        if (not_keys.count(k->name()) == 0 && !k->is_repeated() &&
            k->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
          known.push_back(k->name());
        }
      }
      return absl::InvalidArgumentError(
          absl::StrCat(scheme, "://: unknown parameter '", key, "' (want ",
                       known.empty() ? "none" : absl::StrJoin(known, ", "), ")"));
    }
    RETURN_IF_ERROR(SetOne(*f, key, value, message));
  }
  return absl::OkStatus();
}

}  // namespace legd
