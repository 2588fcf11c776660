#include "drivers/r2000/r2000_options.h"

#include "absl/strings/str_cat.h"
#include "base/host_port.h"
#include "base/status_macros.h"
#include "drivers/r2000/scan_settings.h"
#include "proto/config_rules.h"
#include "proto/uri_fields.h"

namespace legd::r2000 {
absl::StatusOr<v1::R2000SourceConfig> R2000ConfigFromUri(const SourceUri& uri) {
  v1::R2000SourceConfig c;
  // 80: the device's default HTTP port.
  ASSIGN_OR_RETURN(auto address, DeviceAddress(uri, 80));
  c.set_host(address.host);
  c.set_http_port(address.port);
  RETURN_IF_ERROR(SetFieldsFromUriParams("r2000", uri.params, {"host", "http_port"}, &c));
  return c;
}

absl::StatusOr<R2000Options> R2000OptionsFrom(const v1::R2000SourceConfig& c) {
  R2000Options o;
  o.host = c.host();
  o.http_port = static_cast<uint16_t>(c.http_port());
  o.transport = c.transport() == v1::R2000_TRANSPORT_UDP ? Transport::kUdp : Transport::kTcp;
  o.packet_type = c.packet_type() == v1::R2000_PACKET_TYPE_A   ? PacketType::kA
                  : c.packet_type() == v1::R2000_PACKET_TYPE_B ? PacketType::kB
                                                               : PacketType::kC;
  o.scan_frequency_hz = static_cast<int>(c.scan_frequency_hz());
  o.samples_per_scan = static_cast<int>(c.samples_per_scan());
  if (auto s = CheckScanSettings(o.scan_frequency_hz, o.samples_per_scan); !s.ok()) {
    return absl::InvalidArgumentError(s.message());
  }
  o.watchdog_timeout_ms = c.watchdog_timeout_ms();
  o.data_timeout = absl::Milliseconds(c.data_timeout_ms());
  o.publish_incomplete = c.publish_incomplete();
  return o;
}

absl::StatusOr<R2000Options> R2000OptionsFromUri(const SourceUri& uri) {
  ASSIGN_OR_RETURN(auto c, R2000ConfigFromUri(uri));
  MaterializeDefaults(&c);
  RETURN_IF_ERROR(ValidateConfig(c));
  return R2000OptionsFrom(c);
}

}  // namespace legd::r2000
