#include "drivers/hokuyo/scip_codec.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "base/status_macros.h"

namespace legd::hokuyo {
namespace {

// §C1: measurement payload is cut into blocks of 64 characters.
constexpr size_t kBlock = 64;

bool Printable(char c) { return c >= 0x20 && c <= 0x7E; }

// A byte shown in an error message without breaking the log line.
std::string Show(char c) {
  if (Printable(c)) return std::string(1, c);
  return absl::StrCat("0x", absl::Hex(static_cast<uint8_t>(c), absl::kZeroPad2));
}

absl::Status LineError(size_t line, absl::string_view why) {
  return absl::DataLossError(absl::StrCat("SCIP reply line ", line, ": ", why));
}

// Checks the sum of data line `n` (1-based in the reply) and returns its
// payload, the ';' of a key-value line kept.
absl::StatusOr<std::string> CheckDataLine(absl::string_view line, size_t n, SumRule rule) {
  if (line.size() < 2)
    return LineError(n, absl::StrCat("'", line, "' has no payload before its sum"));
  const absl::string_view body = line.substr(0, line.size() - 1);
  const char sum = line.back();
  // A key-value line's sum leaves out the ';' before it (§C11.1). Lines
  // without it are summed whole: a cut line must not pass.
  const absl::string_view summed =
      rule == SumRule::kKeyValue && body.back() == ';' ? body.substr(0, body.size() - 1) : body;
  const char want = ScipChecksum(summed);
  if (sum != want) {
    return LineError(n, absl::StrCat("bad checksum '", Show(sum), "', the line's bytes sum to '",
                                     Show(want), "'"));
  }
  return std::string(body);
}

}  // namespace

absl::StatusOr<uint32_t> DecodeScipValue(absl::string_view chars) {
  if (chars.empty() || chars.size() > 4) {
    return absl::InvalidArgumentError(
        absl::StrCat("a SCIP value has 1 to 4 characters, not ", chars.size()));
  }
  uint32_t v = 0;
  for (char c : chars) {
    if (c < kMinScipChar || c > kMaxScipChar) {
      return absl::DataLossError(
          absl::StrCat("'", Show(c), "' is not a SCIP value character (0x30..0x6F)"));
    }
    v = v << 6 | static_cast<uint32_t>(c - kMinScipChar);
  }
  return v;
}

std::string EncodeScipValue(uint32_t value, int width) {
  width = std::clamp(width, 1, 4);
  const uint32_t max = (1u << (6 * width)) - 1;
  value = std::min(value, max);
  std::string out(static_cast<size_t>(width), kMinScipChar);
  for (int i = width - 1; i >= 0; --i) {
    out[static_cast<size_t>(i)] = static_cast<char>(kMinScipChar + (value & 0x3F));
    value >>= 6;
  }
  return out;
}

char ScipChecksum(absl::string_view line) {
  uint32_t sum = 0;
  for (char c : line) sum += static_cast<uint8_t>(c);
  return static_cast<char>((sum & 0x3F) + 0x30);
}

std::string ScipReply::Command() const {
  // Codes are 2 letters, or 3 for TM0..TM2 and the %-commands (§C1).
  const size_t n =
      echo.size() >= 3 && (echo[0] == '%' || (echo[0] == 'T' && echo[1] == 'M')) ? 3 : 2;
  return echo.substr(0, std::min(n, echo.size()));
}

SumRule SumRuleFor(absl::string_view echo) {
  const absl::string_view code = echo.substr(0, 2);
  return code == "VV" || code == "PP" || code == "II" ? SumRule::kKeyValue : SumRule::kWholeLine;
}

absl::StatusOr<ScipReply> ParseScipReply(absl::Span<const uint8_t> block) {
  const absl::string_view text(reinterpret_cast<const char*>(block.data()), block.size());
  if (text.size() < 2 || text.substr(text.size() - 2) != "\n\n") {
    return absl::DataLossError("SCIP reply does not end with an empty line");
  }
  // Every line but the final empty one; the block ends "\n\n".
  std::vector<absl::string_view> lines = absl::StrSplit(text.substr(0, text.size() - 2), '\n');
  ScipReply r;
  for (size_t i = 0; i < lines.size(); ++i) {
    for (char c : lines[i]) {
      if (!Printable(c))
        return LineError(i + 1, absl::StrCat("byte ", Show(c), " is not printable ASCII"));
    }
  }
  if (lines[0].empty()) return LineError(1, "the echo is empty");
  r.echo = std::string(lines[0]);
  if (lines.size() < 2) return LineError(2, "no status line");
  const absl::string_view status = lines[1];
  if (status.size() != 3)
    return LineError(2, absl::StrCat("status '", status, "' is not 2 characters and a sum"));
  if (ScipChecksum(status.substr(0, 2)) != status[2]) {
    return LineError(
        2, absl::StrCat("bad checksum '", Show(status[2]), "' on status '", status.substr(0, 2),
                        "' (want '", Show(ScipChecksum(status.substr(0, 2))), "')"));
  }
  r.status = std::string(status.substr(0, 2));
  const SumRule rule = SumRuleFor(r.echo);
  for (size_t i = 2; i < lines.size(); ++i) {
    ASSIGN_OR_RETURN(auto payload, CheckDataLine(lines[i], i + 1, rule));
    r.lines.push_back(std::move(payload));
  }
  return r;
}

std::string EncodeScipReply(const ScipReply& reply) {
  std::string out = absl::StrCat(reply.echo, "\n", reply.status,
                                 std::string(1, ScipChecksum(reply.status)), "\n");
  const SumRule rule = SumRuleFor(reply.echo);
  for (const std::string& line : reply.lines) {
    const absl::string_view body(line);
    const bool kv = rule == SumRule::kKeyValue && !body.empty() && body.back() == ';';
    absl::StrAppend(&out, line,
                    std::string(1, ScipChecksum(kv ? body.substr(0, body.size() - 1) : body)),
                    "\n");
  }
  out += "\n";
  return out;
}

std::vector<std::string> SplitScipPayload(absl::string_view payload) {
  std::vector<std::string> blocks;
  for (size_t at = 0; at < payload.size(); at += kBlock)
    blocks.emplace_back(payload.substr(at, kBlock));
  return blocks;
}

}  // namespace legd::hokuyo
