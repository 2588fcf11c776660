#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "drivers/r2000/http_client.h"
#include "drivers/r2000/scan_packet.h"
#include "nlohmann/json.hpp"

namespace legd::r2000 {

// The R2000's PFSDP command interface (device-protocols.md §A1-§A5): one
// HTTP GET per command, JSON replies, device errors as absl::Status (see
// PfsdpErrorStatus). Thread-safe when the HTTP client is.
class PfsdpClient {
 public:
  using Args = std::vector<std::pair<std::string, std::string>>;

  struct ProtocolInfo {
    std::string protocol_name;
    int version_major = 0;
    int version_minor = 0;
    std::vector<std::string> commands;
  };
  struct HandleOptions {
    PacketType packet_type = PacketType::kC;
    int64_t watchdog_timeout_ms = 10000;  // watchdog is always on: a crashed client frees its slot
    std::optional<int32_t> start_angle;   // 1/10000 degree
  };
  struct Handle {
    std::string id;     // opaque
    uint16_t port = 0;  // TCP: the sensor's data port
  };

  PfsdpClient(HttpClientInterface* http, std::string host, uint16_t http_port,
              absl::Duration timeout = absl::Seconds(2));

  // Any command: GET /cmd/<command>?k=v&... with values percent-encoded.
  absl::StatusOr<nlohmann::json> Command(const std::string& command, const Args& args = {});

  absl::StatusOr<ProtocolInfo> GetProtocolInfo();
  // Values as text (numbers printed, arrays joined with ',').
  absl::StatusOr<std::map<std::string, std::string>> GetParameters(
      const std::vector<std::string>& names);
  absl::Status SetParameters(const Args& name_values);
  absl::StatusOr<Handle> RequestHandleTcp(const HandleOptions& options);
  absl::StatusOr<Handle> RequestHandleUdp(const HandleOptions& options, const std::string& address,
                                          uint16_t port);
  absl::Status StartScanOutput(const std::string& handle);
  absl::Status StopScanOutput(const std::string& handle);
  absl::Status FeedWatchdog(const std::string& handle);
  absl::Status ReleaseHandle(const std::string& handle);

  const std::string& base_url() const { return base_url_; }

 private:
  static Args HandleArgs(const HandleOptions& options);
  HttpClientInterface* http_;
  const std::string base_url_;
  const absl::Duration timeout_;
};

}  // namespace legd::r2000
