#include "drivers/sick/sopas_commands.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "drivers/sick/cola_reader.h"
#include "drivers/sick/cola_writer.h"

namespace legd::sick {
namespace {

// Every value read and nothing left: a longer answer is not the one meant.
template <typename T>
absl::StatusOr<T> Finish(const ColaReader& r, const Telegram& t, T value) {
  if (!r.ok())
    return absl::DataLossError(absl::StrCat(t.type, " ", t.name, ": ", r.status().message()));
  if (!r.AtEnd()) {
    return absl::DataLossError(
        absl::StrCat(t.type, " ", t.name, ": unexpected bytes after byte ", r.position()));
  }
  return value;
}

}  // namespace

uint32_t PasswordHashFor(uint8_t level) {
  if (level == kLevelAuthorizedClient) return kPasswordAuthorizedClient;
  if (level == kLevelService) return kPasswordService;
  return 0;
}

std::string SetAccessModeRequest(Dialect dialect, uint8_t level, uint32_t password_hash) {
  return ColaWriter(dialect, "sMN", "SetAccessMode").U8(level).U32(password_hash).payload();
}

std::string ReadRequest(Dialect dialect, absl::string_view variable) {
  return ColaWriter(dialect, "sRN", variable).payload();
}

std::string MethodRequest(Dialect dialect, absl::string_view method) {
  return ColaWriter(dialect, "sMN", method).payload();
}

std::string EventRequest(Dialect dialect, absl::string_view event, bool on) {
  return ColaWriter(dialect, "sEN", event).U8(on ? 1 : 0).payload();
}

std::string ErrorAnswer(Dialect dialect, uint16_t code) {
  if (dialect == Dialect::kColaA)
    return absl::StrCat("sFA ", absl::AsciiStrToUpper(absl::StrCat(absl::Hex(code))));
  return absl::StrCat("sFA", std::string(1, static_cast<char>(code >> 8)),
                      std::string(1, static_cast<char>(code & 0xFF)));
}

absl::Status CheckAnswer(const Telegram& t, absl::string_view request_type,
                         absl::string_view name) {
  if (t.is_error()) {
    return absl::FailedPreconditionError(
        absl::StrCat(request_type, " ", name, " refused: ", DescribeSopasError(t.error_code)));
  }
  const std::string want = AnswerType(request_type);
  const bool type_ok = t.type == want || (request_type == "sMN" && t.type == "sMA");
  if (!type_ok || t.name != name) {
    return absl::NotFoundError(
        absl::StrCat(t.type, " ", t.name, " is not the answer to ", request_type, " ", name));
  }
  return absl::OkStatus();
}

absl::StatusOr<DeviceIdent> DecodeDeviceIdent(Dialect dialect, const Telegram& answer) {
  ColaReader r(dialect, answer.params);
  DeviceIdent id;
  id.type = r.String("device type");
  id.version = r.String("device version");
  return Finish(r, answer, id);
}

absl::StatusOr<uint8_t> DecodeByteResult(Dialect dialect, const Telegram& answer) {
  ColaReader r(dialect, answer.params);
  const uint8_t v = r.U8("result");
  return Finish(r, answer, v);
}

absl::StatusOr<std::string> DecodeStringResult(Dialect dialect, const Telegram& answer) {
  ColaReader r(dialect, answer.params);
  std::string s = r.String("value");
  return Finish(r, answer, std::move(s));
}

absl::StatusOr<std::vector<OutputRange>> DecodeOutputRange(Dialect dialect,
                                                           const Telegram& answer) {
  ColaReader r(dialect, answer.params);
  const uint16_t sectors = r.U16("number of sectors");
  std::vector<OutputRange> out;
  if (r.Fits("sectors", sectors, 12)) {
    for (uint16_t i = 0; i < sectors && r.ok(); ++i) {
      OutputRange o;
      o.resolution = r.U32("angular resolution");
      o.start_angle = r.I32("start angle");
      o.stop_angle = r.I32("stop angle");
      out.push_back(o);
    }
  }
  return Finish(r, answer, std::move(out));
}

}  // namespace legd::sick
