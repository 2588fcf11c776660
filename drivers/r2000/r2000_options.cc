#include "drivers/r2000/r2000_options.h"

#include "absl/strings/str_cat.h"
#include "drivers/r2000/scan_settings.h"
#include "base/host_port.h"

namespace legd::r2000 {
absl::StatusOr<R2000Options> R2000OptionsFromUri(const SourceUri& uri) {
  if (auto s = CheckUriKeys(uri, {"transport", "packet_type", "scan_frequency_hz", "samples_per_scan",
                                  "watchdog_timeout_ms", "data_timeout_ms", "publish_incomplete"});
      !s.ok()) {
    return s;
  }
  R2000Options o;
  auto address = DeviceAddress(uri, o.http_port);  // the device's default HTTP port 80
  if (!address.ok()) return address.status();
  o.host = address->host;
  o.http_port = address->port;
  if (const auto t = uri.params.find("transport"); t != uri.params.end()) {
    if (t->second == "tcp") o.transport = Transport::kTcp;
    else if (t->second == "udp") o.transport = Transport::kUdp;
    else return absl::InvalidArgumentError(absl::StrCat("transport=", t->second, " must be tcp or udp"));
  }
  if (const auto t = uri.params.find("packet_type"); t != uri.params.end()) {
    if (t->second == "A") o.packet_type = PacketType::kA;
    else if (t->second == "B") o.packet_type = PacketType::kB;
    else if (t->second == "C") o.packet_type = PacketType::kC;
    else return absl::InvalidArgumentError(absl::StrCat("packet_type=", t->second, " must be A, B or C"));
  }
  auto freq = IntParam(uri, "scan_frequency_hz", o.scan_frequency_hz, 10, 50);
  if (!freq.ok()) return freq.status();
  auto samples = IntParam(uri, "samples_per_scan", o.samples_per_scan, 72, 25200);
  if (!samples.ok()) return samples.status();
  auto watchdog = IntParam(uri, "watchdog_timeout_ms", o.watchdog_timeout_ms, 300, 3600000);
  if (!watchdog.ok()) return watchdog.status();
  auto data = IntParam(uri, "data_timeout_ms", 1000, 100, 60000);
  if (!data.ok()) return data.status();
  auto incomplete = BoolParam(uri, "publish_incomplete", false);
  if (!incomplete.ok()) return incomplete.status();
  o.scan_frequency_hz = static_cast<int>(*freq);
  o.samples_per_scan = static_cast<int>(*samples);
  if (auto s = CheckScanSettings(o.scan_frequency_hz, o.samples_per_scan); !s.ok()) {
    return absl::InvalidArgumentError(s.message());
  }
  o.watchdog_timeout_ms = *watchdog;
  o.data_timeout = absl::Milliseconds(*data);
  o.publish_incomplete = *incomplete;
  return o;
}

}  // namespace legd::r2000
