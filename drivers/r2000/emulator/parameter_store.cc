#include "drivers/r2000/emulator/parameter_store.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "drivers/r2000/pfsdp_reply.h"
#include "drivers/r2000/scan_settings.h"

namespace legd::r2000 {

PfsdpCheck ParseIntegerArgument(const std::string& name, const std::string& text, int64_t lo,
                                int64_t hi, int64_t* out) {
  int64_t v;
  if (!absl::SimpleAtoi(text, &v))
    return {kPfsdpInvalidValue, absl::StrCat("'", text, "' is not an integer for ", name)};
  if (v < lo || v > hi)
    return {kPfsdpOutOfRange, absl::StrCat(name, "=", v, " is outside ", lo, "..", hi)};
  *out = v;
  return {};
}

ParameterStore::ParameterStore() {
  using K = Kind;
  Add("vendor", "Pepperl+Fuchs", false, K::kText);
  Add("product", "R2000-UHD (legd emulator)", false, K::kText);
  Add("device_family", 1, false, K::kInteger);
  Add("part", "70000000", false, K::kText);
  Add("serial", "EMU-0001", false, K::kText);
  Add("revision_fw", "1.60", false, K::kText);
  Add("revision_hw", "1", false, K::kText);
  Add("max_connections", 3, false, K::kInteger);
  Add("angular_fov", 360, false, K::kNumber);
  Add("radial_range_min", 0.1, false, K::kNumber);
  Add("radial_range_max", 30.0, false, K::kNumber);
  Add("radial_resolution", 1, false, K::kNumber);
  Add("sampling_rate_min", 720, false, K::kInteger);
  Add("sampling_rate_max", 252000, false, K::kInteger);
  Add("scan_frequency_min", 10, false, K::kInteger);
  Add("scan_frequency_max", 50, false, K::kInteger);
  Add("scan_frequency_measured", 35.0, false, K::kNumber);
  Add("status_flags", 0, false, K::kInteger);
  Add("up_time", 0, false, K::kInteger);
  Add("system_time_raw", 0, false, K::kInteger);
  Add("user_tag", "", true, K::kText);
  Add("user_notes", "", true, K::kText);
  Add("scan_frequency", 35, true, K::kInteger);
  params_["scan_frequency"].min = 10;
  params_["scan_frequency"].max = 50;
  Add("samples_per_scan", 3600, true, K::kInteger);
  params_["samples_per_scan"].min = 72;
  params_["samples_per_scan"].max = 25200;
  Add("scan_direction", "ccw", true, K::kChoice);
  params_["scan_direction"].choices = {"ccw", "cw"};
  Add("operating_mode", "measure", true, K::kChoice);
  params_["operating_mode"].choices = {"measure", "emitter_off"};
}

void ParameterStore::Add(const std::string& name, nlohmann::json value, bool writable, Kind kind) {
  Param p;
  p.value = std::move(value);
  p.writable = writable;
  p.kind = kind;
  params_[name] = std::move(p);
}

ParameterStore::Result ParameterStore::Get(const std::vector<std::string>& names,
                                           nlohmann::json* reply) const {
  for (const auto& n : names) {
    if (n.empty()) continue;
    const auto it = params_.find(n);
    if (it == params_.end())
      return {kPfsdpUnknownParameter, absl::StrCat("unknown parameter '", n, "'")};
    (*reply)[n] = it->second.value;
  }
  return {};
}

ParameterStore::Result ParameterStore::Parse(const std::string& name, const Param& p,
                                             const std::string& text, nlohmann::json* value) const {
  switch (p.kind) {
    case Kind::kInteger: {
      int64_t v = 0;
      Result r = ParseIntegerArgument(name, text, static_cast<int64_t>(p.min),
                                      static_cast<int64_t>(p.max), &v);
      if (r.error_code == 0) *value = v;
      return r;
    }
    case Kind::kNumber: {
      double v;
      if (!absl::SimpleAtod(text, &v))
        return {kPfsdpInvalidValue, absl::StrCat("'", text, "' is not a number")};
      *value = v;
      return {};
    }
    case Kind::kChoice:
      for (const auto& c : p.choices) {
        if (c == text) {
          *value = text;
          return {};
        }
      }
      return {kPfsdpInvalidValue, absl::StrCat("'", text, "' is not a value of ", name)};
    case Kind::kText:
      *value = text;
      return {};
  }
  return {kPfsdpInternal, "unreachable"};
}

ParameterStore::Result ParameterStore::Set(
    const std::vector<std::pair<std::string, std::string>>& pairs) {
  if (pairs.empty()) return {kPfsdpArgumentMissing, "no parameter given"};
  std::map<std::string, nlohmann::json> staged;
  for (const auto& [name, text] : pairs) {
    const auto it = params_.find(name);
    if (it == params_.end())
      return {kPfsdpUnknownParameter, absl::StrCat("unknown parameter '", name, "'")};
    if (!it->second.writable)
      return {kPfsdpReadOnly, absl::StrCat("parameter '", name, "' is read-only")};
    nlohmann::json v;
    if (Result r = Parse(name, it->second, text, &v); r.error_code != 0) return r;
    staged[name] = std::move(v);
  }
  // The combination must be one the sensor can scan.
  const auto pick = [&](const char* n) {
    const auto s = staged.find(n);
    return s != staged.end() ? s->second.get<int>() : params_.at(n).value.get<int>();
  };
  if (absl::Status s = CheckScanSettings(pick("scan_frequency"), pick("samples_per_scan"),
                                         params_.at("sampling_rate_max").value.get<int>());
      !s.ok()) {
    return {kPfsdpOutOfRange, std::string(s.message())};
  }
  for (auto& [name, v] : staged) params_[name].value = std::move(v);
  return {};
}

std::vector<std::string> ParameterStore::Names() const {
  std::vector<std::string> out;
  for (const auto& [name, p] : params_) out.push_back(name);
  return out;
}

void ParameterStore::SetDeviceValue(const std::string& name, nlohmann::json value) {
  params_[name].value = std::move(value);
}

int ParameterStore::scan_frequency_hz() const {
  return params_.at("scan_frequency").value.get<int>();
}
int ParameterStore::samples_per_scan() const {
  return params_.at("samples_per_scan").value.get<int>();
}
bool ParameterStore::clockwise() const { return params_.at("scan_direction").value == "cw"; }
bool ParameterStore::emitter_on() const { return params_.at("operating_mode").value == "measure"; }

}  // namespace legd::r2000
