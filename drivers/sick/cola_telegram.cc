#include "drivers/sick/cola_telegram.h"

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "drivers/sick/cola_reader.h"

namespace legd::sick {
namespace {

bool KnownType(absl::string_view t) {
  static constexpr const char* kTypes[] = {"sRN", "sWN", "sMN", "sEN", "sRA", "sWA",
                                           "sAN", "sEA", "sMA", "sSN", "sFA", "sRI"};
  for (const char* k : kTypes) {
    if (t == k) return true;
  }
  return false;
}

}  // namespace

absl::StatusOr<Telegram> ParseTelegram(Dialect dialect, absl::string_view payload) {
  const auto bad = [&](const std::string& why) {
    return absl::DataLossError(absl::StrCat(DialectName(dialect), " telegram: ", why));
  };
  if (payload.size() < 3)
    return bad(absl::StrCat(payload.size(), " bytes, shorter than a command type"));
  Telegram t;
  t.type = std::string(payload.substr(0, 3));
  if (!KnownType(t.type))
    return bad(absl::StrCat("unknown command type '", absl::CHexEscape(t.type), "'"));
  if (t.is_error()) {
    // CoLa-A: "sFA A" (hex text); CoLa-B: "sFA" + u16, no space.
    ColaReader r(dialect, dialect == Dialect::kColaA ? payload.substr(3) : payload.substr(3, 2));
    t.error_code = r.U16("sFA error code");
    if (!r.ok()) return r.status();
    return t;
  }
  if (payload.size() < 5 || payload[3] != ' ')
    return bad(absl::StrCat("no name after '", t.type, "'"));
  const size_t end = payload.find(' ', 4);
  t.name = std::string(
      payload.substr(4, end == absl::string_view::npos ? absl::string_view::npos : end - 4));
  if (t.name.empty()) return bad(absl::StrCat("empty name after '", t.type, "'"));
  if (end != absl::string_view::npos) t.params = std::string(payload.substr(end + 1));
  return t;
}

std::string AnswerType(absl::string_view request_type) {
  if (request_type == "sRN" || request_type == "sRI") return "sRA";
  if (request_type == "sWN") return "sWA";
  if (request_type == "sMN") return "sAN";
  if (request_type == "sEN") return "sEA";
  return "";
}

const char* SopasErrorName(uint16_t code) {
  // Codes 0x00-0x19 agree in SICK's SopasBase, pysicktim and libsick-lms5xx
  // (device-protocols.md §D3, ✔); ComplexArraysNotSupported is 0x1A in one
  // source and 0x20 in another (◐), so both map to it.
  static constexpr const char* kNames[] = {
      "OK",
      "METHODIN_ACCESSDENIED",
      "METHODIN_UNKNOWNINDEX",
      "VARIABLE_UNKNOWNINDEX",
      "LOCALCONDITIONFAILED",
      "INVALID_DATA",
      "UNKNOWN_ERROR",
      "BUFFER_OVERFLOW",
      "BUFFER_UNDERFLOW",
      "ERROR_UNKNOWN_TYPE",
      "VARIABLE_WRITE_ACCESSDENIED",
      "UNKNOWN_CMD_FOR_NAMESERVER",
      "UNKNOWN_COLA_COMMAND",
      "METHODIN_SERVER_BUSY",
      "FLEX_OUT_OF_BOUNDS",
      "EVENTREG_UNKNOWNINDEX",
      "COLA_A_VALUE_OVERFLOW",
      "COLA_A_INVALID_CHARACTER",
      "OSAI_NO_MESSAGE",
      "OSAI_NO_ANSWER_MESSAGE",
      "INTERNAL",
      "HubAddressCorrupted",
      "HubAddressDecoding",
      "HubAddressAddressExceeded",
      "HubAddressBlankExpected",
      "AsyncMethodsAreSuppressed",
      "ComplexArraysNotSupported",
  };
  if (code < sizeof(kNames) / sizeof(kNames[0])) return kNames[code];
  if (code == 0x20) return "ComplexArraysNotSupported";
  return "unknown SOPAS error";
}

std::string DescribeSopasError(uint16_t code) {
  std::string hint;
  if (code == 0x01) hint = " (wrong user level: log in first)";
  if (code == 0x0A) hint = " (read-only, or not logged in)";
  if (code == 0x0D) hint = " (a second command while one is running)";
  return absl::StrCat("sFA 0x", absl::Hex(code, absl::kZeroPad2), " ", SopasErrorName(code), hint);
}

}  // namespace legd::sick
