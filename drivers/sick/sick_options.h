#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/source_uri.h"
#include "drivers/sick/cola_framing.h"
#include "legd/v1/sources.pb.h"

namespace legd::sick {

// Default ports (SICK's API page, device-protocols.md §D1): 2111 for
// CoLa-A, 2112 for CoLa-B. Port and dialect are two settings: a TiM5xx
// answered CoLa-A on 2112 in one real log.
inline constexpr uint16_t kDefaultColaAPort = 2111;
inline constexpr uint16_t kDefaultColaBPort = 2112;

// Everything SickDriver needs, with the units in the names; the sick://
// source URI parses into it (SickConfigFromUri, then SickOptionsFrom).
struct SickOptions {
  std::string host;
  uint16_t port = 0;  // 0: the dialect's default port
  Dialect dialect = Dialect::kColaB;
  // 0: do not log in (a TiM streams without, uos/sick_tim); 3 authorized
  // client (default, as every configuring driver does), 4 service. The
  // hash is the documented one for the level unless set.
  int login_level = 3;
  uint32_t password_hash = 0;
  // With a login: LMCstartmeas and Run before the scan event (laser and
  // motor on; Run also logs out and applies settings).
  bool start_measurement = true;
  absl::Duration connect_timeout = absl::Seconds(2);
  // A request not answered within this is a failed session: the device
  // stays silent on the wrong dialect (§D1), so this is also how a dialect
  // mismatch shows.
  absl::Duration answer_timeout = absl::Seconds(2);
  // A session that delivers no scan for this long is restarted (a stalled
  // stream, a pulled cable).
  absl::Duration data_timeout = absl::Seconds(1);
  absl::Duration backoff_initial = absl::Milliseconds(250);
  absl::Duration backoff_max = absl::Seconds(5);
  // Returns below range_min_m are codes, not distances (§D8).
  double range_min_m = 0.05;
  double range_max_m = 25.0;
};

uint16_t DefaultPort(Dialect dialect);
uint16_t EffectivePort(const SickOptions& options);
// The hash SetAccessMode sends: password_hash, or the level's documented one.
uint32_t EffectivePasswordHash(const SickOptions& options);

// INVALID_ARGUMENT naming the field for an empty host, a level without a
// known hash and no hash given, and any value outside its range (NaN and
// infinities included).
absl::Status ValidateSickOptions(const SickOptions& options);

// sick://HOST[:PORT][?dialect=b|a&login_level=0|3|4&start_measurement=BOOL&
//   connect_timeout_ms=N&answer_timeout_ms=N&data_timeout_ms=N&
//   range_min_m=X&range_max_m=X] into the typed options: CoLa-B on 2112
// unless told otherwise (CoLa-A's default port is 2111). The host, port
// and the keys' types; INVALID_ARGUMENT naming the key.
absl::StatusOr<v1::SickSourceConfig> SickConfigFromUri(const SourceUri& uri);
// The driver's options from the typed ones (which passed the schema's
// rules), checked by ValidateSickOptions.
absl::StatusOr<SickOptions> SickOptionsFrom(const v1::SickSourceConfig& config);
// Both, with the schema's rules between: what a URI alone gives.
absl::StatusOr<SickOptions> SickOptionsFromUri(const SourceUri& uri);

}  // namespace legd::sick
