#include "drivers/hokuyo/hokuyo_options.h"

#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"

namespace legd::hokuyo {
namespace {

// `!(v >= lo && v <= hi)`: a NaN compares false both ways, so it fails.
absl::Status InRange(const char* name, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi)) {
    return absl::InvalidArgumentError(absl::StrCat("hokuyo ", name, " ", v, unit, " is outside ", lo, "..", hi, unit));
  }
  return absl::OkStatus();
}

absl::Status SecondsInRange(const char* name, absl::Duration d, double lo, double hi) {
  return InRange(name, absl::ToDoubleSeconds(d), lo, hi, " s");
}

}  // namespace

absl::Status ValidateHokuyoOptions(const HokuyoOptions& o) {
  if (o.host.empty()) return absl::InvalidArgumentError("hokuyo needs a host");
  const absl::Status checks[] = {
      InRange("port", o.port, 1, 65535, ""),
      InRange("start_step", o.start_step, -1, 9999, ""),
      InRange("end_step", o.end_step, -1, 9999, ""),
      InRange("cluster", o.cluster, 1, 99, ""),
      SecondsInRange("connect_timeout", o.connect_timeout, 0.05, 30),
      SecondsInRange("command_timeout", o.command_timeout, 0.05, 30),
      SecondsInRange("data_timeout", o.data_timeout, 0.05, 60),
      InRange("error_limit", o.error_limit, 0, 10000, ""),
      SecondsInRange("error_window", o.error_window, 0.1, 3600),
      SecondsInRange("backoff_initial", o.backoff_initial, 0.001, 60),
      SecondsInRange("backoff_max", o.backoff_max, absl::ToDoubleSeconds(o.backoff_initial), 600),
  };
  for (const absl::Status& s : checks) {
    if (!s.ok()) return s;
  }
  if (o.start_step >= 0 && o.end_step >= 0 && o.end_step < o.start_step) {
    return absl::InvalidArgumentError(
        absl::StrCat("hokuyo end_step ", o.end_step, " is below start_step ", o.start_step));
  }
  return absl::OkStatus();
}

absl::StatusOr<HokuyoOptions> HokuyoOptionsFromUri(const SourceUri& uri) {
  if (auto s = CheckUriKeys(uri, {"intensities", "start_step", "end_step", "cluster", "above_dmax_is_free",
                                  "reset_on_connect", "connect_timeout_ms", "command_timeout_ms", "data_timeout_ms",
                                  "error_limit"});
      !s.ok()) {
    return s;
  }
  HokuyoOptions o;
  auto address = DeviceAddress(uri, o.port);
  if (!address.ok()) return address.status();
  o.host = address->host;
  o.port = address->port;
  for (auto [key, field] : {std::pair{"intensities", &o.intensities}, std::pair{"above_dmax_is_free", &o.above_dmax_is_free},
                            std::pair{"reset_on_connect", &o.reset_on_connect}}) {
    auto b = BoolParam(uri, key, *field);
    if (!b.ok()) return b.status();
    *field = *b;
  }
  // Steps are checked against the sensor's own range (PP) at connect time
  // too; these are ValidateHokuyoOptions's bounds.
  for (auto [key, field, lo, hi] : {std::tuple{"start_step", &o.start_step, -1, 9999},
                                    std::tuple{"end_step", &o.end_step, -1, 9999},
                                    std::tuple{"cluster", &o.cluster, 1, 99},
                                    std::tuple{"error_limit", &o.error_limit, 0, 10000}}) {
    auto n = IntParam(uri, key, *field, lo, hi);
    if (!n.ok()) return n.status();
    *field = static_cast<int>(*n);
  }
  // The ranges ValidateHokuyoOptions holds the fields to, here in the URI's keys.
  for (auto [key, field, hi_ms] : {std::tuple{"connect_timeout_ms", &o.connect_timeout, 30000},
                                   std::tuple{"command_timeout_ms", &o.command_timeout, 30000},
                                   std::tuple{"data_timeout_ms", &o.data_timeout, 60000}}) {
    auto d = MillisecondsParam(uri, key, *field, 50, hi_ms);
    if (!d.ok()) return d.status();
    *field = *d;
  }
  if (auto s = ValidateHokuyoOptions(o); !s.ok()) return s;
  return o;
}

}  // namespace legd::hokuyo
