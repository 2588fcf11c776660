#include "drivers/sick/cola_reader.h"

#include <cstring>
#include <limits>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace legd::sick {
namespace {

uint64_t MaxOf(size_t width) {
  return width >= 8 ? ~uint64_t{0} : (uint64_t{1} << (8 * width)) - 1;
}

// Hex digits only, 1..16 of them, upper or lower case.
bool ParseHex(absl::string_view t, uint64_t* out) {
  if (t.empty() || t.size() > 16) return false;
  uint64_t v = 0;
  for (char c : t) {
    int d;
    if (c >= '0' && c <= '9')
      d = c - '0';
    else if (c >= 'A' && c <= 'F')
      d = c - 'A' + 10;
    else if (c >= 'a' && c <= 'f')
      d = c - 'a' + 10;
    else
      return false;
    v = v << 4 | static_cast<uint64_t>(d);
  }
  *out = v;
  return true;
}

bool IsDecimal(absl::string_view t) { return !t.empty() && (t[0] == '+' || t[0] == '-'); }

}  // namespace

void ColaReader::Fail(const char* what, const std::string& why) {
  if (status_.ok()) {
    status_ = absl::DataLossError(
        absl::StrCat(DialectName(dialect_), " ", what, " at byte ", at_, ": ", why));
  }
}

bool ColaReader::Take(const char* what, size_t n, absl::string_view* out) {
  if (!ok()) return false;
  if (in_.size() - at_ < n) {
    Fail(what, absl::StrCat("needs ", n, " bytes, ", in_.size() - at_, " left"));
    return false;
  }
  *out = in_.substr(at_, n);
  at_ += n;
  return true;
}

absl::string_view ColaReader::Token(const char* what) {
  if (!ok()) return {};
  while (at_ < in_.size() && in_[at_] == ' ') ++at_;
  const size_t start = at_;
  while (at_ < in_.size() && in_[at_] != ' ') ++at_;
  if (at_ == start) Fail(what, "missing (end of telegram)");
  return in_.substr(start, at_ - start);
}

bool ColaReader::AtEnd() const {
  if (dialect_ == Dialect::kColaB) return at_ == in_.size();
  for (size_t i = at_; i < in_.size(); ++i) {
    if (in_[i] != ' ') return false;
  }
  return true;
}

uint64_t ColaReader::Unsigned(const char* what, size_t width) {
  if (dialect_ == Dialect::kColaB) {
    absl::string_view b;
    if (!Take(what, width, &b)) return 0;
    uint64_t v = 0;
    for (char c : b) v = v << 8 | static_cast<uint8_t>(c);
    return v;
  }
  const absl::string_view t = Token(what);
  if (!ok()) return 0;
  uint64_t v = 0;
  if (IsDecimal(t)) {
    int64_t d = 0;
    if (!absl::SimpleAtoi(t, &d) || d < 0 || static_cast<uint64_t>(d) > MaxOf(width)) {
      Fail(what, absl::StrCat("'", t, "' is not an unsigned ", 8 * width, "-bit decimal"));
      return 0;
    }
    return static_cast<uint64_t>(d);
  }
  if (!ParseHex(t, &v) || v > MaxOf(width)) {
    Fail(what, absl::StrCat("'", t, "' is not an unsigned ", 8 * width, "-bit hex number"));
    return 0;
  }
  return v;
}

bool ColaReader::DecimalToken(const char* what, absl::string_view* token) {
  if (dialect_ != Dialect::kColaA || !ok()) return false;
  const size_t before = at_;
  *token = Token(what);
  if (ok() && IsDecimal(*token)) return true;
  at_ = before;  // hex (or missing): the caller reads it as unsigned
  return false;
}

int64_t ColaReader::Signed(const char* what, size_t width) {
  const int64_t lo = -static_cast<int64_t>(MaxOf(width) / 2) - 1;
  const int64_t hi = static_cast<int64_t>(MaxOf(width) / 2);
  // A decimal token carries its own sign; hex is the two's complement of
  // the field's width, read as unsigned and cast.
  absl::string_view t;
  if (DecimalToken(what, &t)) {
    int64_t d = 0;
    if (!absl::SimpleAtoi(t, &d) || d < lo || d > hi) {
      Fail(what, absl::StrCat("'", t, "' is not a signed ", 8 * width, "-bit decimal"));
      return 0;
    }
    return d;
  }
  const uint64_t u = Unsigned(what, width);
  return u > static_cast<uint64_t>(hi)
             ? static_cast<int64_t>(u) - static_cast<int64_t>(MaxOf(width)) - 1
             : static_cast<int64_t>(u);
}

float ColaReader::Float(const char* what) {
  absl::string_view t;
  if (DecimalToken(what, &t)) {
    float f = 0;
    if (!absl::SimpleAtof(t, &f)) Fail(what, absl::StrCat("'", t, "' is not a decimal number"));
    return f;
  }
  const uint32_t bits = static_cast<uint32_t>(Unsigned(what, 4));
  float f;
  std::memcpy(&f, &bits, sizeof(f));
  return f;
}

std::string ColaReader::String(const char* what) {
  const uint16_t n = U16(what);
  if (!ok() || n == 0) return {};
  absl::string_view s;
  if (dialect_ == Dialect::kColaA) {
    // One space after the length, then exactly n characters, spaces and all.
    absl::string_view space;
    if (!Take(what, 1, &space)) return {};
    if (space != " ") {
      Fail(what, "no space after the string's length");
      return {};
    }
  }
  if (!Take(what, n, &s)) return {};
  return std::string(s);
}

std::string ColaReader::Fixed(const char* what, size_t size) {
  absl::string_view s;
  if (dialect_ == Dialect::kColaA) {
    s = Token(what);
    if (ok() && s.size() != size)
      Fail(what, absl::StrCat("'", s, "' is not ", size, " characters"));
  } else {
    Take(what, size, &s);
  }
  return ok() ? std::string(s) : std::string();
}

bool ColaReader::Fits(const char* what, size_t count, size_t width) {
  if (!ok()) return false;
  const size_t per_value = dialect_ == Dialect::kColaB ? width : 2;
  const size_t left = in_.size() - at_;
  // CoLa-A: the first value's space may already have been consumed.
  const size_t need = count * per_value - (dialect_ == Dialect::kColaA && count > 0 ? 1 : 0);
  if (count > left || need > left) {
    Fail(what, absl::StrCat(count, " values do not fit in the ", left, " bytes left"));
    return false;
  }
  return true;
}

void ColaReader::SkipValues(const char* what, size_t count, size_t width) {
  for (size_t i = 0; i < count && ok(); ++i) (void)Unsigned(what, width);
}

}  // namespace legd::sick
