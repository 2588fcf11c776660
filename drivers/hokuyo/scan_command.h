#pragma once

#include <cstddef>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace legd::hokuyo {

// An MD (distances) or ME (distances and intensities) request (§C3):
// "MD" ssss eeee cc i nn, e.g. "MD0000108000000". Shared by the driver,
// which sends it, and the emulator, which parses it.
struct ScanCommand {
  bool intensities = false;  // ME instead of MD
  int start_step = 0;        // 0..9999, four digits
  int end_step = 1080;
  int cluster = 1;   // 0..99; 0 is the same as 1
  int interval = 0;  // 0..9: every (interval+1)-th scan is sent
  int scans = 0;     // 0..99; 0 = until QT

  std::string Text() const;  // without the line feed
  // Values per scan: ⌈(end − start + 1) / cluster⌉ (§C3, ◐).
  size_t values() const;
  int cluster_or_one() const { return cluster < 1 ? 1 : cluster; }
  // Characters per step value: 3 for MD, 3 + 3 for ME (§C3).
  size_t chars_per_value() const { return intensities ? 6 : 3; }
  // What each scan reply's echo starts with: the command up to the scan
  // count, whose two digits the sensor replaces by the remaining count
  // (pitfall §C11.3).
  std::string EchoPrefix() const { return Text().substr(0, 13); }
};

// Parses "MDsssseeeeccinn[;tag]" or "ME..." (the tag is dropped). Fields
// that are not all digits or out of order are INVALID_ARGUMENT, with the
// SCIP status a sensor answers in `status` (§C2: 01..07, 0C for a wrong
// length ✘).
struct ParsedScanCommand {
  ScanCommand command;
  std::string tag;
};
absl::StatusOr<ParsedScanCommand> ParseScanCommand(absl::string_view line, std::string* status);

}  // namespace legd::hokuyo
