#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "nlohmann/json.hpp"

namespace legd::r2000 {

// An integer argument as the device checks it: 200 when it does not parse,
// 210 outside lo..hi. Shared by parameters and handle arguments.
struct PfsdpCheck {
  int error_code = 0;
  std::string error_text = "success";
};
PfsdpCheck ParseIntegerArgument(const std::string& name, const std::string& text, int64_t lo,
                                int64_t hi, int64_t* out);

// The emulated sensor's global parameters (device-protocols.md §A6) with the
// device's access and value rules: unknown names are error 110, writes to
// read-only parameters 220, values that do not parse 200, values outside
// their range or an impossible frequency x samples combination 210.
// set_parameter is all-or-nothing, as one request may carry several pairs.
class ParameterStore {
 public:
  using Result = PfsdpCheck;

  ParameterStore();

  // Adds one key per name to `reply`. Empty names (a trailing ';') are skipped.
  Result Get(const std::vector<std::string>& names, nlohmann::json* reply) const;
  Result Set(const std::vector<std::pair<std::string, std::string>>& pairs);
  // Every parameter name, for list_parameters.
  std::vector<std::string> Names() const;

  // Read-only values the device itself updates (uptime, measured frequency).
  void SetDeviceValue(const std::string& name, nlohmann::json value);

  int scan_frequency_hz() const;
  int samples_per_scan() const;
  bool clockwise() const;
  bool emitter_on() const;

 private:
  enum class Kind { kInteger, kNumber, kText, kChoice };
  struct Param {
    nlohmann::json value;
    bool writable = false;
    Kind kind = Kind::kText;
    double min = 0, max = 0;           // kInteger
    std::vector<std::string> choices;  // kChoice
  };
  void Add(const std::string& name, nlohmann::json value, bool writable, Kind kind);
  Result Parse(const std::string& name, const Param& p, const std::string& text,
               nlohmann::json* value) const;

  std::map<std::string, Param> params_;
};

}  // namespace legd::r2000
