#include "drivers/sick/sick_options.h"

#include <tuple>
#include <utility>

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

absl::StatusOr<SickOptions> SickOptionsFromUri(const SourceUri& uri) {
  if (auto s = CheckUriKeys(uri, {"dialect", "login_level", "start_measurement", "connect_timeout_ms",
                                  "answer_timeout_ms", "data_timeout_ms", "range_min_m", "range_max_m"});
      !s.ok()) {
    return s;
  }
  SickOptions o;
  if (const auto d = uri.params.find("dialect"); d != uri.params.end()) {
    if (d->second == "a") o.dialect = Dialect::kColaA;
    else if (d->second == "b") o.dialect = Dialect::kColaB;
    else return absl::InvalidArgumentError(absl::StrCat("dialect=", d->second, " must be a (CoLa-A) or b (CoLa-B)"));
  }
  auto address = DeviceAddress(uri, 0);  // 0: the dialect's default port
  if (!address.ok()) return address.status();
  o.host = address->host;
  o.port = address->port;
  auto login = IntParam(uri, "login_level", o.login_level, 0, 4);
  if (!login.ok()) return login.status();
  // Levels 1 and 2 have no documented password hash, and a URI carries none.
  if (*login == 1 || *login == 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("login_level=", *login, " must be 0 (none), 3 (authorized client) or 4 (service)"));
  }
  o.login_level = static_cast<int>(*login);
  auto start = BoolParam(uri, "start_measurement", o.start_measurement);
  if (!start.ok()) return start.status();
  o.start_measurement = *start;
  // The ranges ValidateSickOptions holds the fields to, here in the URI's keys.
  for (auto [key, field, lo_ms] : {std::tuple{"connect_timeout_ms", &o.connect_timeout, 10},
                                   std::tuple{"answer_timeout_ms", &o.answer_timeout, 10},
                                   std::tuple{"data_timeout_ms", &o.data_timeout, 50}}) {
    auto d = MillisecondsParam(uri, key, *field, lo_ms, 60000);
    if (!d.ok()) return d.status();
    *field = *d;
  }
  auto range_min = NumberParam(uri, "range_min_m", o.range_min_m, 0, 10);
  if (!range_min.ok()) return range_min.status();
  auto range_max = NumberParam(uri, "range_max_m", o.range_max_m, 0, 1000);
  if (!range_max.ok()) return range_max.status();
  o.range_min_m = *range_min;
  o.range_max_m = *range_max;
  if (auto s = ValidateSickOptions(o); !s.ok()) return s;
  return o;
}

}  // namespace legd::sick
