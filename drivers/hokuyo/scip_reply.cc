#include "drivers/hokuyo/scip_reply.h"

#include <cmath>
#include <limits>
#include <tuple>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd::hokuyo {
namespace {

absl::StatusOr<std::map<std::string, std::string>> KeyValuesOf(const ScipReply& reply,
                                                               absl::string_view what) {
  if (reply.status != "00") {
    return absl::FailedPreconditionError(absl::StrCat(what, " answered status ", reply.status));
  }
  return ParseKeyValues(reply);
}

absl::Status IntKey(const std::map<std::string, std::string>& kv, const char* key, int lo, int hi,
                    int* out) {
  const auto it = kv.find(key);
  if (it == kv.end()) return absl::DataLossError(absl::StrCat("PP has no ", key));
  int v = 0;
  if (!absl::SimpleAtoi(it->second, &v) || !(v >= lo && v <= hi)) {
    return absl::DataLossError(
        absl::StrCat("PP ", key, " '", it->second, "' is not an integer in ", lo, "..", hi));
  }
  *out = v;
  return absl::OkStatus();
}

std::string Key(const std::map<std::string, std::string>& kv, const char* key) {
  const auto it = kv.find(key);
  return it == kv.end() ? "" : it->second;
}

}  // namespace

absl::StatusOr<std::map<std::string, std::string>> ParseKeyValues(const ScipReply& reply) {
  std::map<std::string, std::string> kv;
  for (size_t i = 0; i < reply.lines.size(); ++i) {
    const std::string& line = reply.lines[i];
    const size_t colon = line.find(':');
    if (colon == std::string::npos || colon == 0 || line.back() != ';') {
      return absl::DataLossError(
          absl::StrCat(reply.Command(), " line ", i + 3, " '", line, "' is not KEY:value;"));
    }
    kv[line.substr(0, colon)] = line.substr(colon + 1, line.size() - colon - 2);
  }
  return kv;
}

double SensorParameters::StepAngleRad(double step) const { return (step - afrt) * 2 * M_PI / ares; }

absl::StatusOr<SensorParameters> ParseSensorParameters(const ScipReply& reply) {
  ASSIGN_OR_RETURN(auto kv, KeyValuesOf(reply, "PP"));
  SensorParameters p;
  p.model = Key(kv, "MODL");
  // Four decimal digits is all an MD request can name (§C3).
  for (const auto& [key, lo, hi, out] :
       {std::make_tuple("DMIN", 0, 1000000, &p.dmin_mm),
        std::make_tuple("DMAX", 1, 1000000, &p.dmax_mm), std::make_tuple("ARES", 1, 9999, &p.ares),
        std::make_tuple("AMIN", 0, 9999, &p.amin), std::make_tuple("AMAX", 0, 9999, &p.amax),
        std::make_tuple("AFRT", 0, 9999, &p.afrt),
        std::make_tuple("SCAN", 1, 100000, &p.scan_rpm)}) {
    RETURN_IF_ERROR(IntKey(kv, key, lo, hi, out));
  }
  if (!(p.dmin_mm < p.dmax_mm)) {
    return absl::DataLossError(
        absl::StrCat("PP DMIN ", p.dmin_mm, " is not below DMAX ", p.dmax_mm));
  }
  if (!(p.amin <= p.amax)) {
    return absl::DataLossError(absl::StrCat("PP AMIN ", p.amin, " is above AMAX ", p.amax));
  }
  return p;
}

std::string VersionInfo::Describe() const {
  return absl::StrCat(vendor, " ", product, " serial ", serial, " fw ", firmware, ", ", protocol);
}

absl::StatusOr<VersionInfo> ParseVersionInfo(const ScipReply& reply) {
  ASSIGN_OR_RETURN(auto kv, KeyValuesOf(reply, "VV"));
  VersionInfo v;
  v.vendor = Key(kv, "VEND");
  v.product = Key(kv, "PROD");
  v.firmware = Key(kv, "FIRM");
  v.protocol = Key(kv, "PROT");
  v.serial = Key(kv, "SERI");
  return v;
}

absl::StatusOr<RawScan> DecodeScanReply(const ScipReply& reply, const ScanCommand& command) {
  const std::string prefix = command.EchoPrefix();
  if (reply.echo.compare(0, prefix.size(), prefix) != 0 || reply.echo.size() < 15) {
    return absl::DataLossError(
        absl::StrCat("scan echo '", reply.echo, "' is not of ", prefix, "nn"));
  }
  RawScan raw;
  if (!absl::SimpleAtoi(reply.echo.substr(13, 2), &raw.remaining) || raw.remaining < 0) {
    return absl::DataLossError(absl::StrCat("scan echo '", reply.echo, "' has no remaining count"));
  }
  if (reply.status != "99") {
    return absl::FailedPreconditionError(
        absl::StrCat("scan reply status ", reply.status, ", not 99"));
  }
  if (reply.lines.empty() || reply.lines[0].size() != 4) {
    return absl::DataLossError("scan reply has no 4-character timestamp line");
  }
  auto ts = DecodeScipValue(reply.lines[0]);
  if (!ts.ok()) return absl::DataLossError(absl::StrCat("scan timestamp: ", ts.status().message()));
  raw.timestamp_ms = *ts;
  // Values straddle the 64-character blocks: join them first (§C11.5).
  std::string payload;
  for (size_t i = 1; i < reply.lines.size(); ++i) payload += reply.lines[i];
  const size_t width = command.chars_per_value();
  const size_t n = command.values();
  if (payload.size() != n * width) {
    return absl::DataLossError(absl::StrCat("scan payload has ", payload.size(),
                                            " characters, not ", n, " × ", width, " for ", prefix));
  }
  raw.distance_mm.resize(n);
  if (command.intensities) raw.intensity.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const absl::string_view value(payload.data() + j * width, width);
    auto d = DecodeScipValue(value.substr(0, 3));
    if (!d.ok())
      return absl::DataLossError(absl::StrCat("scan value ", j, ": ", d.status().message()));
    raw.distance_mm[j] = *d;
    if (command.intensities) {
      auto e = DecodeScipValue(value.substr(3, 3));
      if (!e.ok())
        return absl::DataLossError(absl::StrCat("scan intensity ", j, ": ", e.status().message()));
      raw.intensity[j] = *e;
    }
  }
  return raw;
}

LaserScan ToLaserScan(const RawScan& raw, const SensorParameters& params,
                      const ScanCommand& command, absl::Time step0, bool above_dmax_is_free) {
  LaserScan s;
  const int cluster = command.cluster_or_one();
  const double step_s = params.step_time_s();
  // A cluster's value is given the angle of its first step, as the
  // libraries do (§C7).
  s.angle_min_rad = params.StepAngleRad(command.start_step);
  s.angle_increment_rad = cluster * 2 * M_PI / params.ares;
  s.range_min_m = params.dmin_mm / 1000.0;
  s.range_max_m = params.dmax_mm / 1000.0;
  s.acquisition_time = step0 + absl::Seconds(command.start_step * step_s);
  const size_t n = raw.distance_mm.size();
  s.ranges_m.resize(n);
  s.beam_time_offset_s.resize(n);
  const uint32_t lo = static_cast<uint32_t>(params.dmin_mm),
                 hi = static_cast<uint32_t>(params.dmax_mm);
  const float above = above_dmax_is_free ? std::numeric_limits<float>::infinity()
                                         : std::numeric_limits<float>::quiet_NaN();
  for (size_t j = 0; j < n; ++j) {
    const uint32_t d = raw.distance_mm[j];
    s.ranges_m[j] = d < lo   ? std::numeric_limits<float>::quiet_NaN()
                    : d > hi ? above
                             : static_cast<float>(d / 1000.0);
    s.beam_time_offset_s[j] = static_cast<float>(static_cast<double>(j) * cluster * step_s);
  }
  s.intensities.assign(raw.intensity.begin(), raw.intensity.end());
  return s;
}

}  // namespace legd::hokuyo
