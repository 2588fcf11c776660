#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "drivers/sick/cola_framing.h"

namespace legd::sick {

// Reads the parameters of one telegram (what follows "sSN LMDscandata ")
// value by value in either dialect (device-protocols.md §D4):
//
// CoLa-A: space-separated tokens. Unsigned numbers are hex without leading
// zeros (leading zeros accepted), signed ones the hex of their two's
// complement (FFF92230 = -450000), floats eight hex digits of their
// IEEE-754 bits; a token starting with + or - is decimal in every case,
// and the notations may be mixed within one telegram. Strings are a hex
// length, a space and that many characters, which may include spaces.
// CoLa-B: big-endian binary of the field's width; strings a u16 length and
// the bytes.
//
// The first failure sticks: later reads return 0 and leave the position,
// so a decoder reads a whole block and checks ok() before it trusts a
// count. Nothing is read past the end.
class ColaReader {
 public:
  ColaReader(Dialect dialect, absl::string_view params) : dialect_(dialect), in_(params) {}

  uint8_t U8(const char* what) { return static_cast<uint8_t>(Unsigned(what, 1)); }
  uint16_t U16(const char* what) { return static_cast<uint16_t>(Unsigned(what, 2)); }
  uint32_t U32(const char* what) { return static_cast<uint32_t>(Unsigned(what, 4)); }
  int16_t I16(const char* what) { return static_cast<int16_t>(Signed(what, 2)); }
  int32_t I32(const char* what) { return static_cast<int32_t>(Signed(what, 4)); }
  float Float(const char* what);
  std::string String(const char* what);
  // A name of `size` plain characters without a length (channel contents:
  // "DIST1", "RSSI1"; event type "FDIN").
  std::string Fixed(const char* what, size_t size);
  // Raw bytes (CoLa-B) or tokens (CoLa-A) of a block this reader does not
  // interpret, `count` values of `width` bytes each.
  void SkipValues(const char* what, size_t count, size_t width);

  // Fails unless `count` values of `width` bytes can still follow (CoLa-B:
  // count x width bytes; CoLa-A: count tokens of at least one digit and a
  // space), so that a corrupt count allocates nothing.
  bool Fits(const char* what, size_t count, size_t width);

  bool ok() const { return status_.ok(); }
  const absl::Status& status() const { return status_; }
  // True when nothing but spaces is left.
  bool AtEnd() const;
  size_t position() const { return at_; }

 private:
  uint64_t Unsigned(const char* what, size_t width);
  int64_t Signed(const char* what, size_t width);
  absl::string_view Token(const char* what);
  // CoLa-A: takes the next token if it is +/- decimal, else leaves it.
  bool DecimalToken(const char* what, absl::string_view* token);
  bool Take(const char* what, size_t n, absl::string_view* out);
  void Fail(const char* what, const std::string& why);

  const Dialect dialect_;
  const absl::string_view in_;
  size_t at_ = 0;
  absl::Status status_;
};

}  // namespace legd::sick
