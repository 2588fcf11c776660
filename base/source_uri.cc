#include "base/source_uri.h"

#include <algorithm>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/status_macros.h"

namespace legd {

absl::StatusOr<SourceUri> ParseSourceUri(const std::string& uri,
                                         const std::string& default_scheme) {
  SourceUri out;
  absl::string_view rest = uri;
  const size_t sep = rest.find("://");
  if (sep == absl::string_view::npos) {
    if (default_scheme.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("'", uri, "' is not scheme://path"));
    }
    out.scheme = default_scheme;
  } else {
    out.scheme = std::string(rest.substr(0, sep));
    rest.remove_prefix(sep + 3);
  }
  const std::vector<absl::string_view> parts = absl::StrSplit(rest, absl::MaxSplits('?', 1));
  out.path = std::string(parts[0]);
  // An empty path ("ingest://") is the kind's to judge: most refuse it.
  if (parts.size() == 2) {
    for (absl::string_view kv : absl::StrSplit(parts[1], '&', absl::SkipEmpty())) {
      const std::vector<absl::string_view> p = absl::StrSplit(kv, absl::MaxSplits('=', 1));
      if (p.size() != 2 || p[0].empty()) {
        return absl::InvalidArgumentError(absl::StrCat("'", uri, "': bad parameter '", kv, "'"));
      }
      out.params[std::string(p[0])] = std::string(p[1]);
    }
  }
  return out;
}

absl::Status CheckUriKeys(const SourceUri& uri, std::initializer_list<const char*> allowed) {
  for (const auto& [k, v] : uri.params) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      return absl::InvalidArgumentError(absl::StrCat(uri.scheme, "://: unknown parameter '", k,
                                                     "' (want ", absl::StrJoin(allowed, ", "),
                                                     ")"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<double> PositiveParam(const SourceUri& uri, const std::string& key,
                                     double fallback) {
  const auto it = uri.params.find(key);
  if (it == uri.params.end()) return fallback;
  double v = 0;
  if (!absl::SimpleAtod(it->second, &v) || !(v > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(uri.scheme, "://: ", key, " must be > 0, got '", it->second, "'"));
  }
  return v;
}

absl::StatusOr<int64_t> IntParam(const SourceUri& uri, const std::string& key, int64_t fallback,
                                 int64_t lo, int64_t hi) {
  const auto it = uri.params.find(key);
  if (it == uri.params.end()) return fallback;
  int64_t v;
  if (!absl::SimpleAtoi(it->second, &v) || !(v >= lo && v <= hi)) {
    return absl::InvalidArgumentError(
        absl::StrCat(key, "=", it->second, " must be an integer in ", lo, "..", hi));
  }
  return v;
}

absl::StatusOr<double> NumberParam(const SourceUri& uri, const std::string& key, double fallback,
                                   double lo, double hi) {
  const auto it = uri.params.find(key);
  if (it == uri.params.end()) return fallback;
  double v;
  if (!absl::SimpleAtod(it->second, &v) || !(v >= lo && v <= hi)) {  // NaN fails too
    return absl::InvalidArgumentError(
        absl::StrCat(key, "=", it->second, " must be a number in ", lo, "..", hi));
  }
  return v;
}

absl::StatusOr<bool> BoolParam(const SourceUri& uri, const std::string& key, bool fallback) {
  const auto it = uri.params.find(key);
  if (it == uri.params.end()) return fallback;
  if (it->second == "true") return true;
  if (it->second == "false") return false;
  return absl::InvalidArgumentError(
      absl::StrCat(uri.scheme, "://: ", key, " must be true or false, got '", it->second, "'"));
}

absl::StatusOr<HostPort> DeviceAddress(const SourceUri& uri, uint16_t default_port) {
  const std::string form = absl::StrCat(uri.scheme, "://");
  if (uri.path.empty())
    return absl::InvalidArgumentError(absl::StrCat(form, " needs a host: ", form, "HOST[:PORT]"));
  const std::string& path = uri.path;
  const size_t colons = static_cast<size_t>(std::count(path.begin(), path.end(), ':'));
  if (path.front() == '[' && path.back() == ']')
    return HostPort{path.substr(1, path.size() - 2), default_port};
  if (path.front() != '[' && colons == 0) return HostPort{path, default_port};
  if (path.front() != '[' && colons > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(form, path, ": IPv6 hosts need brackets, e.g. [fe80::1]"));
  }
  auto hp = ParseHostPort(uri.path);
  if (!hp.ok())
    return absl::InvalidArgumentError(absl::StrCat(form, uri.path, ": ", hp.status().message()));
  if (hp->port == 0)
    return absl::InvalidArgumentError(
        absl::StrCat(form, uri.path, ": port 0 is not a device port"));
  return hp;
}

absl::StatusOr<absl::Duration> MillisecondsParam(const SourceUri& uri, const std::string& key,
                                                 absl::Duration fallback, int64_t lo_ms,
                                                 int64_t hi_ms) {
  ASSIGN_OR_RETURN(auto ms, IntParam(uri, key, absl::ToInt64Milliseconds(fallback), lo_ms, hi_ms));
  return absl::Milliseconds(ms);
}

}  // namespace legd
