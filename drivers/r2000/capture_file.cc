#include "drivers/r2000/capture_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace legd::r2000 {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = absl::ascii_tolower(c);
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

absl::StatusOr<std::vector<ScanPacket>> ReadCaptureFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return absl::NotFoundError(
        absl::StrCat("cannot read capture '", path, "': ", std::strerror(errno)));
  }
  return ParseCapture(in, path);
}

absl::StatusOr<std::vector<ScanPacket>> ParseCapture(std::istream& in, const std::string& path) {
  std::vector<ScanPacket> packets;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string hex(absl::StripAsciiWhitespace(line));
    if (hex.empty()) continue;
    const auto bad = [&](const std::string& why) {
      return absl::DataLossError(absl::StrCat(path, ":", line_no, ": ", why));
    };
    if (hex.size() % 2 != 0) return bad("odd number of hex digits");
    std::vector<uint8_t> bytes(hex.size() / 2);
    for (size_t i = 0; i < bytes.size(); ++i) {
      const int hi = HexValue(hex[2 * i]), lo = HexValue(hex[2 * i + 1]);
      if (hi < 0 || lo < 0) return bad("not hex");
      bytes[i] = static_cast<uint8_t>(hi << 4 | lo);
    }
    auto p = ParseScanPacket(bytes);
    if (!p.ok()) return bad(std::string(p.status().message()));
    packets.push_back(std::move(*p));
  }
  if (packets.empty()) return absl::DataLossError(absl::StrCat(path, ": no packets"));
  return packets;
}

}  // namespace legd::r2000
