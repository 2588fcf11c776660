#include "drivers/hokuyo/hokuyo_options.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "proto/config_rules.h"
#include "proto/uri_fields.h"

namespace legd::hokuyo {
namespace {

// `!(v >= lo && v <= hi)`: a NaN compares false both ways, so it fails.
absl::Status InRange(const char* name, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi)) {
    return absl::InvalidArgumentError(
        absl::StrCat("hokuyo ", name, " ", v, unit, " is outside ", lo, "..", hi, unit));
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

absl::StatusOr<v1::HokuyoSourceConfig> HokuyoConfigFromUri(const SourceUri& uri) {
  v1::HokuyoSourceConfig c;
  // c.port(): the schema's default, 10940.
  ASSIGN_OR_RETURN(auto address, DeviceAddress(uri, static_cast<uint16_t>(c.port())));
  c.set_host(address.host);
  c.set_port(address.port);
  RETURN_IF_ERROR(SetFieldsFromUriParams("hokuyo", uri.params, {"host", "port"}, &c));
  return c;
}

absl::StatusOr<HokuyoOptions> HokuyoOptionsFrom(const v1::HokuyoSourceConfig& c) {
  HokuyoOptions o;
  o.host = c.host();
  o.port = static_cast<uint16_t>(c.port());
  o.intensities = c.intensities();
  o.start_step = c.start_step();
  o.end_step = c.end_step();
  o.cluster = static_cast<int>(c.cluster());
  o.above_dmax_is_free = c.above_dmax_is_free();
  o.reset_on_connect = c.reset_on_connect();
  o.connect_timeout = absl::Milliseconds(c.connect_timeout_ms());
  o.command_timeout = absl::Milliseconds(c.command_timeout_ms());
  o.data_timeout = absl::Milliseconds(c.data_timeout_ms());
  o.error_limit = static_cast<int>(c.error_limit());
  RETURN_IF_ERROR(ValidateHokuyoOptions(o));
  return o;
}

absl::StatusOr<HokuyoOptions> HokuyoOptionsFromUri(const SourceUri& uri) {
  ASSIGN_OR_RETURN(auto c, HokuyoConfigFromUri(uri));
  RETURN_IF_ERROR(ValidateConfig(c));
  return HokuyoOptionsFrom(c);
}

}  // namespace legd::hokuyo
