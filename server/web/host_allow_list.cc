#include "server/web/host_allow_list.h"

#include <arpa/inet.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "base/host_port.h"

namespace legd::web {
namespace {

bool IsIpLiteral(const std::string& host) {
  unsigned char addr[sizeof(in6_addr)];
  return inet_pton(AF_INET, host.c_str(), addr) == 1 ||
         inet_pton(AF_INET6, host.c_str(), addr) == 1;
}

}  // namespace

absl::StatusOr<HostAllowList> HostAllowList::ForListener(std::vector<std::string> entries,
                                                         const HostPort& address) {
  const std::string host = address.host.find(':') != std::string::npos
                               ? absl::StrCat("[", address.host, "]")
                               : address.host;
  entries.push_back(address.port == 0 ? host : absl::StrCat(host, ":", address.port));
  return Create(entries);
}

absl::StatusOr<HostAllowList> HostAllowList::Create(const std::vector<std::string>& entries) {
  HostAllowList list;
  for (const std::string& e : entries) {
    auto parsed = ParseHostMaybePort(e);
    if (!parsed.ok())
      return absl::InvalidArgumentError(absl::StrCat("allowed host: ", parsed.status().message()));
    list.entries_.push_back({absl::AsciiStrToLower(parsed->host), parsed->port});
  }
  return list;
}

bool HostAllowList::Allows(const char* host_header) const {
  if (host_header == nullptr) return false;
  auto parsed = ParseHostMaybePort(host_header);
  if (!parsed.ok()) return false;
  // Host names are case-insensitive (RFC 4343); IP literals have hex digits.
  const std::string host = absl::AsciiStrToLower(parsed->host);
  if (host == "localhost" || IsIpLiteral(host)) return true;
  for (const Entry& e : entries_) {
    if (e.host == host && (!e.port.has_value() || e.port == parsed->port)) return true;
  }
  return false;
}

}  // namespace legd::web
