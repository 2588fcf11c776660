#include "drivers/hokuyo/scan_command.h"

#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace legd::hokuyo {
namespace {

// A field of all digits, or -1.
int Digits(absl::string_view s) {
  int v = 0;
  if (s.empty() ||
      !std::all_of(s.begin(), s.end(), [](char c) { return absl::ascii_isdigit(c); }) ||
      !absl::SimpleAtoi(s, &v)) {
    return -1;
  }
  return v;
}

absl::Status Refuse(std::string* status, const char* code, absl::string_view why) {
  *status = code;
  return absl::InvalidArgumentError(absl::StrCat(why, " (status ", code, ")"));
}

}  // namespace

std::string ScanCommand::Text() const {
  return absl::StrFormat("%s%04d%04d%02d%01d%02d", intensities ? "ME" : "MD", start_step, end_step,
                         cluster, interval, scans);
}

size_t ScanCommand::values() const {
  if (end_step < start_step) return 0;
  const int c = cluster_or_one();
  return static_cast<size_t>((end_step - start_step + c) / c);
}

absl::StatusOr<ParsedScanCommand> ParseScanCommand(absl::string_view line, std::string* status) {
  ParsedScanCommand p;
  const size_t semi = line.find(';');
  if (semi != absl::string_view::npos) {
    p.tag = std::string(line.substr(semi + 1));
    line = line.substr(0, semi);
  }
  if (line.substr(0, 2) != "MD" && line.substr(0, 2) != "ME") {
    return absl::InvalidArgumentError(absl::StrCat("'", line, "' is not MD or ME"));
  }
  // Which status a wrong length earns is not in any source read (✘ 0C).
  if (line.size() != 15)
    return Refuse(status, "0C", absl::StrCat("'", line, "' is not 15 characters"));
  ScanCommand& c = p.command;
  c.intensities = line[1] == 'E';
  c.start_step = Digits(line.substr(2, 4));
  c.end_step = Digits(line.substr(6, 4));
  c.cluster = Digits(line.substr(10, 2));
  c.interval = Digits(line.substr(12, 1));
  c.scans = Digits(line.substr(13, 2));
  if (c.start_step < 0) return Refuse(status, "01", "start step is not a number");
  if (c.end_step < 0) return Refuse(status, "02", "end step is not a number");
  if (c.cluster < 0) return Refuse(status, "03", "cluster count is not a number");
  if (c.interval < 0) return Refuse(status, "06", "scan interval is not a number");
  if (c.scans < 0) return Refuse(status, "07", "number of scans is not a number");
  if (c.end_step < c.start_step) return Refuse(status, "05", "end step is below the start step");
  return p;
}

}  // namespace legd::hokuyo
