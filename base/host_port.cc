#include "base/host_port.h"

#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd {

absl::StatusOr<HostPort> ParseHostPort(absl::string_view text) {
  const auto bad = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat("'", text, "' is not host:port (", why, ")"));
  };
  const size_t colon = text.rfind(':');
  if (colon == absl::string_view::npos) return bad("no ':port'");
  absl::string_view host = text.substr(0, colon);
  const absl::string_view port_text = text.substr(colon + 1);
  if (absl::StartsWith(host, "[")) {
    if (!absl::EndsWith(host, "]")) return bad("unclosed '['");
    host = host.substr(1, host.size() - 2);
  } else if (absl::StrContains(host, ':')) {
    return bad("IPv6 hosts need brackets, e.g. [::1]:50051");
  }
  if (host.empty()) return bad("empty host");
  uint32_t port = 0;
  if (port_text.empty() || !absl::SimpleAtoi(port_text, &port) || port > 65535 ||
      port_text.find_first_not_of("0123456789") != absl::string_view::npos) {
    return bad("port must be 0..65535");
  }
  return HostPort{std::string(host), static_cast<uint16_t>(port)};
}

absl::StatusOr<HostMaybePort> ParseHostMaybePort(absl::string_view text) {
  const bool bracketed = absl::StartsWith(text, "[");
  const bool has_port = bracketed ? !absl::EndsWith(text, "]") : absl::StrContains(text, ':');
  HostMaybePort out;
  if (has_port) {
    ASSIGN_OR_RETURN(auto hp, ParseHostPort(text));
    out = {std::move(hp.host), hp.port};
  } else {
    out.host = std::string(bracketed ? text.substr(1, text.size() - 2) : text);
  }
  const auto valid = [bracketed](char c) {
    return bracketed ? absl::ascii_isxdigit(c) || c == ':' || c == '.'
                     : absl::ascii_isalnum(c) || c == '-' || c == '.' || c == '_';
  };
  if (out.host.empty() || !std::all_of(out.host.begin(), out.host.end(), valid)) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", text, "' is not a host name or address with an optional :port"));
  }
  return out;
}

std::string FormatHostPort(absl::string_view host, int port) {
  if (absl::StrContains(host, ':')) return absl::StrCat("[", host, "]:", port);
  return absl::StrCat(host, ":", port);
}

}  // namespace legd
