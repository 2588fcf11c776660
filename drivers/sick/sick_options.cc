#include "drivers/sick/sick_options.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/sick/sopas_commands.h"
#include "proto/config_rules.h"
#include "proto/uri_fields.h"

namespace legd::sick {
namespace {

// Written so that NaN fails: every comparison with NaN is false.
absl::Status InRange(const char* name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    return absl::InvalidArgumentError(
        absl::StrCat("sick: ", name, " = ", v, " outside [", lo, ", ", hi, "]"));
  }
  return absl::OkStatus();
}

}  // namespace

uint16_t DefaultPort(Dialect dialect) {
  return dialect == Dialect::kColaA ? kDefaultColaAPort : kDefaultColaBPort;
}

uint16_t EffectivePort(const SickOptions& o) {
  return o.port != 0 ? o.port : DefaultPort(o.dialect);
}

uint32_t EffectivePasswordHash(const SickOptions& o) {
  return o.password_hash != 0 ? o.password_hash
                              : PasswordHashFor(static_cast<uint8_t>(o.login_level));
}

absl::Status ValidateSickOptions(const SickOptions& o) {
  if (o.host.empty()) return absl::InvalidArgumentError("sick: host must be set");
  const struct {
    const char* name;
    double value, lo, hi;
  } ranges[] = {
      {"login_level", static_cast<double>(o.login_level), 0, 4},
      {"connect_timeout_s", absl::ToDoubleSeconds(o.connect_timeout), 0.01, 60},
      {"answer_timeout_s", absl::ToDoubleSeconds(o.answer_timeout), 0.01, 60},
      {"data_timeout_s", absl::ToDoubleSeconds(o.data_timeout), 0.05, 60},
      {"backoff_initial_s", absl::ToDoubleSeconds(o.backoff_initial), 0.001, 60},
      {"backoff_max_s", absl::ToDoubleSeconds(o.backoff_max),
       absl::ToDoubleSeconds(o.backoff_initial), 600},
      {"range_min_m", o.range_min_m, 0, 10},
      {"range_max_m", o.range_max_m, o.range_min_m, 1000},
  };
  for (const auto& r : ranges) {
    RETURN_IF_ERROR(InRange(r.name, r.value, r.lo, r.hi));
  }
  if (o.login_level > 0 && EffectivePasswordHash(o) == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("sick: login_level ", o.login_level,
                     " has no documented password hash; set password_hash"));
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::SickSourceConfig> SickConfigFromUri(const SourceUri& uri) {
  v1::SickSourceConfig c;
  // 0: the dialect's default port.
  ASSIGN_OR_RETURN(auto address, DeviceAddress(uri, 0));
  c.set_host(address.host);
  c.set_port(address.port);
  RETURN_IF_ERROR(SetFieldsFromUriParams("sick", uri.params, {"host", "port"}, &c));
  return c;
}

absl::StatusOr<SickOptions> SickOptionsFrom(const v1::SickSourceConfig& c) {
  // Levels 1 and 2 have no documented password hash, and the config carries none.
  if (c.login_level() == 1 || c.login_level() == 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("login_level ", c.login_level(),
                     " must be 0 (none), 3 (authorized client) or 4 (service)"));
  }
  SickOptions o;
  o.host = c.host();
  o.port = static_cast<uint16_t>(c.port());
  o.dialect = c.dialect() == v1::SICK_DIALECT_COLA_A ? Dialect::kColaA : Dialect::kColaB;
  o.login_level = static_cast<int>(c.login_level());
  o.start_measurement = c.start_measurement();
  o.connect_timeout = absl::Milliseconds(c.connect_timeout_ms());
  o.answer_timeout = absl::Milliseconds(c.answer_timeout_ms());
  o.data_timeout = absl::Milliseconds(c.data_timeout_ms());
  o.range_min_m = c.range_min_m();
  o.range_max_m = c.range_max_m();
  RETURN_IF_ERROR(ValidateSickOptions(o));
  return o;
}

absl::StatusOr<SickOptions> SickOptionsFromUri(const SourceUri& uri) {
  ASSIGN_OR_RETURN(auto c, SickConfigFromUri(uri));
  RETURN_IF_ERROR(ValidateConfig(c));
  return SickOptionsFrom(c);
}

}  // namespace legd::sick
