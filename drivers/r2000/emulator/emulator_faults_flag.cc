#include "drivers/r2000/emulator/emulator_faults_flag.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace legd::r2000 {

absl::StatusOr<EmulatorFaults> ParseEmulatorFaults(const std::string& text) {
  EmulatorFaults f;
  if (text.empty() || text == "none") return f;
  for (absl::string_view item : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    const std::pair<absl::string_view, absl::string_view> kv =
        absl::StrSplit(item, absl::MaxSplits('=', 1));
    const std::string name(kv.first);
    const auto probability = [&](double* out) -> absl::Status {
      double p;
      if (!absl::SimpleAtod(kv.second, &p) || p < 0 || p > 1) {
        return absl::InvalidArgumentError(
            absl::StrCat("fault ", name, " needs a probability in 0..1, got '", kv.second, "'"));
      }
      *out = p;
      return absl::OkStatus();
    };
    absl::Status s;
    if (name == "split_writes")
      f.split_writes = true;
    else if (name == "v100")
      f.v100_header = true;
    else if (name == "stall")
      f.stall = true;
    else if (name == "ignore_feeds")
      f.ignore_watchdog_feeds = true;
    else if (name == "unreachable")
      f.unreachable = true;
    else if (name == "garbage")
      s = probability(&f.garbage_probability);
    else if (name == "udp_drop")
      s = probability(&f.udp_drop_probability);
    else if (name == "udp_reorder")
      s = probability(&f.udp_reorder_probability);
    else {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown fault '", name,
                       "' (known: split_writes, garbage=P, udp_drop=P, udp_reorder=P, v100, stall, "
                       "ignore_feeds, unreachable)"));
    }
    if (!s.ok()) return s;
  }
  return f;
}

}  // namespace legd::r2000
