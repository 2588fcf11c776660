#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/source_uri.h"
#include "legd/v1/sources.pb.h"

namespace legd::hokuyo {

// Everything the live driver needs, with the units in the names. The
// defaults follow Hokuyo's and ROS's drivers (device-protocols.md §C10).
struct HokuyoOptions {
  std::string host;
  uint16_t port = 10940;     // the sensor's SCIP port (§C1); 1..65535
  bool intensities = false;  // ME (distance + intensity) instead of MD
  // Steps to request; -1 takes AMIN/AMAX from PP. Checked against PP at
  // connect time, since only the sensor knows its range.
  int start_step = -1;
  int end_step = -1;
  int cluster = 1;  // 1..99 neighbouring steps per value (§C3)
  // Whether a distance above PP's DMAX (a UST's ≈65533, "nothing
  // detected" by one source only, §C8 ◐) is free space (+inf) rather than
  // unknown (NaN). Off: unknown blocks the stop zone towards it, which is
  // safe but stops a robot facing open space beyond DMAX. Turn on only
  // once a real unit has shown what it sends there.
  bool above_dmax_is_free = false;
  // RS after QT on connect: zeroes the sensor's clock and settings left by
  // another client (hokuyo_node's habit; urg_library only sends QT).
  bool reset_on_connect = true;
  absl::Duration connect_timeout = absl::Seconds(1);  // 0.05..30 s
  absl::Duration command_timeout = absl::Seconds(1);  // each handshake reply; 0.05..30 s
  // No complete scan for this long ends the session (stall, pulled cable):
  // about 16 scan periods, urg_library's choice (§C10 step 6 ◐). 0.05..60 s
  absl::Duration data_timeout = absl::Milliseconds(400);
  // More than `error_limit` refused scan replies close the connection and
  // reconnect; the count is forgotten after `error_window` without one
  // (§C10 step 5; urg_node2's error_limit 4 and error_reset_period 5 s,
  // read in its source). 0..10000 and 0.1..3600 s.
  int error_limit = 4;
  absl::Duration error_window = absl::Seconds(5);
  absl::Duration backoff_initial = absl::Milliseconds(250);  // 0.001..60 s
  absl::Duration backoff_max = absl::Seconds(5);             // backoff_initial..600 s
};

// INVALID_ARGUMENT naming the first field out of its range. Written so
// that a NaN or an unset value fails too.
absl::Status ValidateHokuyoOptions(const HokuyoOptions& options);

// hokuyo://HOST[:PORT][?intensities=BOOL&start_step=N&end_step=N&cluster=N&
//   above_dmax_is_free=BOOL&reset_on_connect=BOOL&connect_timeout_ms=N&
//   command_timeout_ms=N&data_timeout_ms=N&error_limit=N] into the typed
// options: port 10940 unless given. The host, port and the keys' types;
// INVALID_ARGUMENT naming the key.
absl::StatusOr<v1::HokuyoSourceConfig> HokuyoConfigFromUri(const SourceUri& uri);
// The driver's options from the typed ones (which passed the schema's
// rules), checked by ValidateHokuyoOptions.
absl::StatusOr<HokuyoOptions> HokuyoOptionsFrom(const v1::HokuyoSourceConfig& config);
// Both, with the schema's rules between: what a URI alone gives.
absl::StatusOr<HokuyoOptions> HokuyoOptionsFromUri(const SourceUri& uri);

}  // namespace legd::hokuyo
