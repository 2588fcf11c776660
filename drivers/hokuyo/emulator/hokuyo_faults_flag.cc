#include "drivers/hokuyo/emulator/hokuyo_faults_flag.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace legd::hokuyo {
namespace {

absl::Status Probability(const std::string& name, absl::string_view text, double* out) {
  double p;
  if (!absl::SimpleAtod(text, &p) || !(p >= 0 && p <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("fault ", name, " needs a probability in 0..1, got '", text, "'"));
  }
  *out = p;
  return absl::OkStatus();
}

absl::Status ErrorCode(absl::string_view text, std::string* out) {
  const bool scip =
      text.size() == 2 && text[0] >= 0x30 && text[0] <= 0x7E && text[1] >= 0x30 && text[1] <= 0x7E;
  if (!scip || text == "99" || text == "00") {
    return absl::InvalidArgumentError(
        absl::StrCat("fault error_code needs a status such as 50, got '", text, "'"));
  }
  *out = std::string(text);
  return absl::OkStatus();
}

absl::Status Offset(absl::string_view text, uint32_t* out) {
  uint32_t v;
  if (!absl::SimpleAtoi(text, &v) || !(v <= 0xFFFFFF)) {
    return absl::InvalidArgumentError(
        absl::StrCat("fault timestamp_offset_ms needs 0..16777215, got '", text, "'"));
  }
  *out = v;
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<HokuyoFaults> ParseHokuyoFaults(const std::string& text) {
  HokuyoFaults f;
  if (text.empty() || text == "none") return f;
  for (absl::string_view item : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    const std::pair<absl::string_view, absl::string_view> kv =
        absl::StrSplit(item, absl::MaxSplits('=', 1));
    const std::string name(kv.first);
    absl::Status s;
    if (name == "split_writes")
      f.split_writes = true;
    else if (name == "stall")
      f.stall = true;
    else if (name == "garbage")
      s = Probability(name, kv.second, &f.garbage_probability);
    else if (name == "bad_checksum")
      s = Probability(name, kv.second, &f.bad_checksum_probability);
    else if (name == "error_status")
      s = Probability(name, kv.second, &f.error_status_probability);
    else if (name == "error_code")
      s = ErrorCode(kv.second, &f.error_status);
    else if (name == "timestamp_offset_ms")
      s = Offset(kv.second, &f.timestamp_offset_ms);
    else {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown fault '", name,
                       "' (known: split_writes, garbage=P, bad_checksum=P, error_status=P, "
                       "error_code=XX, stall, "
                       "timestamp_offset_ms=N)"));
    }
    if (!s.ok()) return s;
  }
  return f;
}

}  // namespace legd::hokuyo
