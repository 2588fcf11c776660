#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace legd::hokuyo {

// SCIP 2.0's character encoding and reply layout (device-protocols.md
// §C1, §C5). Pure: no sockets, no clocks. Every function takes any bytes
// and answers with a value or a Status; none of them can crash on input.

// A k-character value (k = 1..4): 6 bits per character, each + 0x30, most
// significant first. 2 characters for MS/GS, 3 for MD/ME/GD and
// intensities, 4 for timestamps (§C5).
inline constexpr char kMinScipChar = 0x30;
inline constexpr char kMaxScipChar = 0x6F;
absl::StatusOr<uint32_t> DecodeScipValue(absl::string_view chars);
// The inverse; `width` 1..4. A value that does not fit is clamped to the
// largest the width holds (2^(6·width) − 1), which an emulator wants for
// "out of range" rather than a wrapped value.
std::string EncodeScipValue(uint32_t value, int width);

// The sum character of a line: (Σ bytes & 0x3F) + 0x30 (§C1).
char ScipChecksum(absl::string_view line);

// One whole reply: the echo line, the two status characters, and the
// payload of each data line with its sum removed and checked. For VV, PP
// and II the lines read "KEY:value;S" and S does not cover the ';' (§C1,
// pitfall §C11.1); the ';' is kept in `lines` so that the decoder can tell
// a key-value line from a cut one.
struct ScipReply {
  std::string echo;
  std::string status;  // two characters, compared as a string (§C11.8)
  std::vector<std::string> lines;

  // The command code the echo starts with: "MD", "PP", "TM0", "%ST" ...
  std::string Command() const;
};

// Which rule the data lines' sums follow.
enum class SumRule { kWholeLine, kKeyValue };
// VV, PP and II answer key-value lines; everything else sums whole lines.
SumRule SumRuleFor(absl::string_view echo);

// Parses one reply block: the bytes from the echo through the empty line
// that ends it ("...\n\n", as ScipFramer cuts them). DATA_LOSS names the
// line that is wrong (1-based, the echo being line 1) and why.
absl::StatusOr<ScipReply> ParseScipReply(absl::Span<const uint8_t> block);

// The block a device sends for `reply`: echo, status with its sum, each
// line with its sum (by the echo's rule), and the empty line. Lines are
// written as given; a payload longer than 64 characters is the caller's
// to split (SplitScipPayload).
std::string EncodeScipReply(const ScipReply& reply);
// Cuts measurement data into the 64-character blocks a scan reply carries.
std::vector<std::string> SplitScipPayload(absl::string_view payload);

}  // namespace legd::hokuyo
