#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "drivers/sick/cola_framing.h"

namespace legd::sick {

// One telegram's command type, name and raw parameters
// (device-protocols.md §D3): "sRA DeviceIdent <params>". Requests are
// sRN/sWN/sMN/sEN, answers sRA/sWA/sAN/sEA (and sMA: method accepted,
// result later), events sSN; sFA is an error and carries a code instead of
// a name: "sFA A" in CoLa-A (hex text), "sFA" + u16 big-endian in CoLa-B.
struct Telegram {
  std::string type;         // "sRA"
  std::string name;         // "DeviceIdent"; empty for sFA
  std::string params;       // what follows the name and its space, raw
  uint16_t error_code = 0;  // sFA only

  bool is_error() const { return type == "sFA"; }
};

// Splits a framed payload. DATA_LOSS for anything that is not a CoLa
// telegram (too short, no space after the type, an unknown type letter).
absl::StatusOr<Telegram> ParseTelegram(Dialect dialect, absl::string_view payload);

// The type an answer to `request_type` has ("sRN" -> "sRA"); empty for a
// type that gets no answer.
std::string AnswerType(absl::string_view request_type);

// SOPAS error names (SopasBase), e.g. 0x0A "VARIABLE_WRITE_ACCESSDENIED".
const char* SopasErrorName(uint16_t code);
// "sFA 0x0A VARIABLE_WRITE_ACCESSDENIED (read-only, or not logged in)".
std::string DescribeSopasError(uint16_t code);

}  // namespace legd::sick
