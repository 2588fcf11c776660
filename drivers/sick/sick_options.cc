#include "drivers/sick/sick_options.h"

#include "absl/strings/str_cat.h"
#include "drivers/sick/sopas_commands.h"

namespace legd::sick {
namespace {

// Written so that NaN fails: every comparison with NaN is false.
absl::Status InRange(const char* name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    return absl::InvalidArgumentError(absl::StrCat("sick: ", name, " = ", v, " outside [", lo, ", ", hi, "]"));
  }
  return absl::OkStatus();
}

}  // namespace

uint16_t DefaultPort(Dialect dialect) {
  return dialect == Dialect::kColaA ? kDefaultColaAPort : kDefaultColaBPort;
}

uint16_t EffectivePort(const SickOptions& o) { return o.port != 0 ? o.port : DefaultPort(o.dialect); }

uint32_t EffectivePasswordHash(const SickOptions& o) {
  return o.password_hash != 0 ? o.password_hash : PasswordHashFor(static_cast<uint8_t>(o.login_level));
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
      {"backoff_max_s", absl::ToDoubleSeconds(o.backoff_max), absl::ToDoubleSeconds(o.backoff_initial), 600},
      {"range_min_m", o.range_min_m, 0, 10},
      {"range_max_m", o.range_max_m, o.range_min_m, 1000},
  };
  for (const auto& r : ranges) {
    if (absl::Status s = InRange(r.name, r.value, r.lo, r.hi); !s.ok()) return s;
  }
  if (o.login_level > 0 && EffectivePasswordHash(o) == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("sick: login_level ", o.login_level, " has no documented password hash; set password_hash"));
  }
  return absl::OkStatus();
}

}  // namespace legd::sick
