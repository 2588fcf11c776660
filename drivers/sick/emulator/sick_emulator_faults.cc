#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "drivers/sick/emulator/sick_emulator.h"

namespace legd::sick {

absl::StatusOr<SickEmulatorFaults> ParseSickEmulatorFaults(const std::string& text) {
  SickEmulatorFaults f;
  if (text.empty() || text == "none") return f;
  const struct {
    const char* name;
    bool* flag;
  } flags[] = {{"stall", &f.stall},
               {"split_writes", &f.split_writes},
               {"device_error", &f.device_error},
               {"refuse_login", &f.refuse_login}};
  const struct {
    const char* name;
    double* p;
  } probabilities[] = {{"garbage", &f.garbage_probability},
                       {"bad_checksum", &f.bad_checksum_probability},
                       {"drop", &f.drop_probability}};
  for (absl::string_view item : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    const std::pair<absl::string_view, absl::string_view> kv =
        absl::StrSplit(item, absl::MaxSplits('=', 1));
    bool known = false;
    for (const auto& fl : flags) {
      if (kv.first == fl.name) *fl.flag = known = true;
    }
    for (const auto& pr : probabilities) {
      if (kv.first != pr.name) continue;
      known = true;
      if (!absl::SimpleAtod(kv.second, pr.p) || !(*pr.p >= 0 && *pr.p <= 1)) {
        return absl::InvalidArgumentError(absl::StrCat(
            "fault ", kv.first, " needs a probability in 0..1, got '", kv.second, "'"));
      }
    }
    if (kv.first == "timestamp_offset_us") {
      known = true;
      if (!absl::SimpleAtoi(kv.second, &f.timestamp_offset_us)) {
        return absl::InvalidArgumentError(
            absl::StrCat("timestamp_offset_us needs an integer, got '", kv.second, "'"));
      }
    }
    if (!known) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown fault '", kv.first,
                       "' (known: stall, split_writes, garbage=P, bad_checksum=P, drop=P, "
                       "device_error, refuse_login, "
                       "timestamp_offset_us=N)"));
    }
  }
  return f;
}

}  // namespace legd::sick
