#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace legd {

// The API's error details, shared by the server (which attaches them) and
// clients (which read them). Errors that a client acts on carry google.rpc
// error details, so clients
// branch on a stable reason or a field, never on the message's words:
// an ErrorInfo (domain "legd.io", a reason below, metadata) and, for a bad
// request, a BadRequest naming each field. They ride on absl::Status as
// payloads keyed by their type URL, and ToGrpcStatus (proto/grpc_status.h) packs them into the
// google.rpc.Status of the `grpc-status-details-bin` trailer (gRPC's rich
// error model), which every gRPC language's status library reads.
inline constexpr char kErrorDomain[] = "legd.io";

// The reasons (google.rpc.ErrorInfo.reason): stable, UPPER_SNAKE_CASE; a new
// one is an API addition, a renamed one a breaking change (docs/api.md).
inline constexpr char kReasonLoopbackOnly[] =
    "LOOPBACK_ONLY";  // control from another host without a token
inline constexpr char kReasonTokenMissing[] =
    "TOKEN_MISSING";  // no `authorization: Bearer` metadata
inline constexpr char kReasonTokenInvalid[] = "TOKEN_INVALID";  // malformed or wrong token
inline constexpr char kReasonTrackNotFound[] =
    "TRACK_NOT_FOUND";  // LockTarget: no confirmed person with that id
inline constexpr char kReasonNoPersonNearby[] =
    "NO_PERSON_NEARBY";  // LockTarget nearest: nobody in range
inline constexpr char kReasonFeederBusy[] =
    "FEEDER_BUSY";  // PublishScans: another client feeds the source
inline constexpr char kReasonNotIngestSource[] =
    "NOT_INGEST_SOURCE";  // PublishScans without --lidar=ingest://
inline constexpr char kReasonTooManyStreams[] =
    "TOO_MANY_STREAMS";  // server.max_streams_per_connection reached
inline constexpr char kReasonTooManyFilters[] =
    "TOO_MANY_FILTERS";  // StreamTracks: 64 distinct range/region filters in use
inline constexpr char kReasonInvalidField[] =
    "INVALID_FIELD";  // with a BadRequest naming the field

// `s` with an ErrorInfo of `reason` (replacing any earlier one). OK stays OK.
absl::Status WithReason(absl::Status s, absl::string_view reason,
                        const std::map<std::string, std::string>& metadata = {});
// INVALID_ARGUMENT `message` with a BadRequest violation of `field` (its
// path in the request, e.g. "max_rate_hz"), and the reason INVALID_FIELD.
absl::Status FieldError(absl::string_view field, absl::string_view message);

// The reason `s` carries, or "".
std::string ReasonOf(const absl::Status& s);
// The fields a BadRequest in `s` names, with their descriptions.
std::vector<std::pair<std::string, std::string>> FieldViolationsOf(const absl::Status& s);

}  // namespace legd
