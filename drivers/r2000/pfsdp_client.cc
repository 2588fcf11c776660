#include "drivers/r2000/pfsdp_client.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "drivers/r2000/pfsdp_reply.h"

namespace legd::r2000 {
namespace {

// RFC 3986 unreserved characters stay; everything else is %XX (so ';' in a
// list value travels as %3B, which the device decodes).
std::string PercentEncode(const std::string& s) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out += {'%', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return out;
}

}  // namespace

PfsdpClient::PfsdpClient(HttpClientInterface* http, std::string host, uint16_t http_port,
                         absl::Duration timeout)
    : http_(http),
      base_url_(absl::StrCat(
          "http://", host.find(':') != std::string::npos ? absl::StrCat("[", host, "]") : host, ":",
          http_port, "/cmd/")),
      timeout_(timeout) {}

absl::StatusOr<nlohmann::json> PfsdpClient::Command(const std::string& command, const Args& args) {
  std::string url = base_url_ + command;
  for (size_t i = 0; i < args.size(); ++i) {
    absl::StrAppend(&url, i == 0 ? "?" : "&", PercentEncode(args[i].first), "=",
                    PercentEncode(args[i].second));
  }
  auto response = http_->Get(url, timeout_);
  if (!response.ok()) {
    return absl::Status(response.status().code(),
                        absl::StrCat("r2000 ", command, ": ", response.status().message()));
  }
  return ParsePfsdpReply(command, response->status, response->body);
}

absl::StatusOr<PfsdpClient::ProtocolInfo> PfsdpClient::GetProtocolInfo() {
  ASSIGN_OR_RETURN(auto reply, Command("get_protocol_info"));
  ProtocolInfo info;
  auto name = ReplyString(reply, "protocol_name");
  auto major = ReplyInteger(reply, "version_major", 0, 1000);
  auto minor = ReplyInteger(reply, "version_minor", 0, 1000);
  if (!name.ok()) return name.status();
  if (!major.ok()) return major.status();
  if (!minor.ok()) return minor.status();
  info.protocol_name = *name;
  info.version_major = static_cast<int>(*major);
  info.version_minor = static_cast<int>(*minor);
  if (const auto c = reply.find("commands"); c != reply.end() && c->is_array()) {
    for (const auto& v : *c) {
      if (v.is_string()) info.commands.push_back(v.get<std::string>());
    }
  }
  return info;
}

absl::StatusOr<std::map<std::string, std::string>> PfsdpClient::GetParameters(
    const std::vector<std::string>& names) {
  ASSIGN_OR_RETURN(auto reply, Command("get_parameter", {{"list", absl::StrJoin(names, ";")}}));
  std::map<std::string, std::string> out;
  for (const auto& n : names) {
    ASSIGN_OR_RETURN(auto v, ReplyString(reply, n));
    out[n] = v;
  }
  return out;
}

absl::Status PfsdpClient::SetParameters(const Args& name_values) {
  return Command("set_parameter", name_values).status();
}

PfsdpClient::Args PfsdpClient::HandleArgs(const HandleOptions& o) {
  Args args = {{"packet_type", std::string(1, static_cast<char>(o.packet_type))},
               {"watchdog", "on"},
               {"watchdogtimeout", absl::StrCat(o.watchdog_timeout_ms)}};
  if (o.start_angle) args.emplace_back("start_angle", absl::StrCat(*o.start_angle));
  return args;
}

absl::StatusOr<PfsdpClient::Handle> PfsdpClient::RequestHandleTcp(const HandleOptions& options) {
  ASSIGN_OR_RETURN(auto reply, Command("request_handle_tcp", HandleArgs(options)));
  auto id = ReplyString(reply, "handle");
  auto port = ReplyInteger(reply, "port", 1, 65535);
  if (!id.ok()) return id.status();
  if (!port.ok())
    return absl::DataLossError(
        absl::StrCat("r2000 request_handle_tcp: bad data port: ", port.status().message()));
  return Handle{*id, static_cast<uint16_t>(*port)};
}

absl::StatusOr<PfsdpClient::Handle> PfsdpClient::RequestHandleUdp(const HandleOptions& options,
                                                                  const std::string& address,
                                                                  uint16_t port) {
  Args args = {{"address", address}, {"port", absl::StrCat(port)}};
  for (auto& a : HandleArgs(options)) args.push_back(std::move(a));
  ASSIGN_OR_RETURN(auto reply, Command("request_handle_udp", args));
  ASSIGN_OR_RETURN(auto id, ReplyString(reply, "handle"));
  return Handle{id, port};
}

absl::Status PfsdpClient::StartScanOutput(const std::string& handle) {
  return Command("start_scanoutput", {{"handle", handle}}).status();
}
absl::Status PfsdpClient::StopScanOutput(const std::string& handle) {
  return Command("stop_scanoutput", {{"handle", handle}}).status();
}
absl::Status PfsdpClient::FeedWatchdog(const std::string& handle) {
  return Command("feed_watchdog", {{"handle", handle}}).status();
}
absl::Status PfsdpClient::ReleaseHandle(const std::string& handle) {
  return Command("release_handle", {{"handle", handle}}).status();
}

}  // namespace legd::r2000
