#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/source_uri.h"
#include "drivers/r2000/scan_packet.h"
#include "legd/v1/sources.pb.h"

namespace legd::r2000 {

enum class Transport { kTcp, kUdp };

// Everything the live driver needs, with the units in the names.
struct R2000Options {
  std::string host;
  uint16_t http_port = 80;
  Transport transport = Transport::kTcp;
  PacketType packet_type = PacketType::kC;
  int scan_frequency_hz = 35;   // 10..50
  int samples_per_scan = 3600;  // one of AllowedSamplesPerScan()
  int64_t watchdog_timeout_ms = 5000;
  // A session that delivers no complete scan for this long is restarted
  // (a stalled stream, a pulled cable).
  absl::Duration data_timeout = absl::Seconds(1);
  absl::Duration http_timeout = absl::Seconds(2);
  absl::Duration backoff_initial = absl::Milliseconds(250);
  absl::Duration backoff_max = absl::Seconds(5);
  bool publish_incomplete = false;
};

// r2000://HOST[:HTTP_PORT][?transport=tcp|udp&packet_type=A|B|C&
//   scan_frequency_hz=N&samples_per_scan=N&watchdog_timeout_ms=N&
//   data_timeout_ms=N&publish_incomplete=BOOL] into the typed options:
// the host and port and the keys' types; INVALID_ARGUMENT naming the key.
absl::StatusOr<v1::R2000SourceConfig> R2000ConfigFromUri(const SourceUri& uri);
// The driver's options from the typed ones, which passed the schema's
// rules; INVALID_ARGUMENT for a frequency and sample count above the
// device's 252 kHz.
absl::StatusOr<R2000Options> R2000OptionsFrom(const v1::R2000SourceConfig& config);
// Both, with the schema's rules between: what a URI alone gives.
absl::StatusOr<R2000Options> R2000OptionsFromUri(const SourceUri& uri);

}  // namespace legd::r2000
