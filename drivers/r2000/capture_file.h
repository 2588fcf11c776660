#pragma once

#include <istream>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "drivers/r2000/scan_packet.h"

namespace legd::r2000 {

// Reads an R2000 capture in the hex text format of ../shared/data/r2000/
// (one packet per line as lower- or upper-case hex, no separators; blank
// lines ignored) and parses every packet. A missing file is NOT_FOUND; a bad
// line is DATA_LOSS naming the file and line.
absl::StatusOr<std::vector<ScanPacket>> ReadCaptureFile(const std::string& path);
// The same from a stream; `path` names it in errors.
absl::StatusOr<std::vector<ScanPacket>> ParseCapture(std::istream& in, const std::string& path);

}  // namespace legd::r2000
