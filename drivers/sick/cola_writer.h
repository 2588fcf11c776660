#pragma once

#include <cstdint>
#include <string>

#include "absl/strings/string_view.h"
#include "drivers/sick/cola_framing.h"

namespace legd::sick {

// Builds one telegram payload ("sMN SetAccessMode 3 F4724744") in either
// dialect, the inverse of ColaReader and ParseTelegram: the command type
// and name, then each value. CoLa-A puts a space before every value and
// writes numbers as devices do (upper-case hex without leading zeros, the
// two's complement for negatives) unless set_decimal() asks for the +/-
// decimal notation; CoLa-B puts one space after the name and the values
// raw, big-endian. The payload still needs FrameTelegram.
class ColaWriter {
 public:
  ColaWriter(Dialect dialect, absl::string_view type, absl::string_view name);

  ColaWriter& U8(uint8_t v) { return Unsigned(v, 1); }
  ColaWriter& U16(uint16_t v) { return Unsigned(v, 2); }
  ColaWriter& U32(uint32_t v) { return Unsigned(v, 4); }
  ColaWriter& I16(int16_t v) { return Signed(v, 2); }
  ColaWriter& I32(int32_t v) { return Signed(v, 4); }
  ColaWriter& Float(float v);
  ColaWriter& String(absl::string_view s);
  ColaWriter& Fixed(absl::string_view s);  // a name without a length ("DIST1")
  // Answers keep the space after the name even without values in CoLa-B
  // (recorded device answers, device-protocols.md §D2).
  ColaWriter& TrailingSpace();
  // CoLa-A: integers as +N / -N from here on (mLMPsetscancfg wants signed
  // angles so; devices may send either form).
  ColaWriter& set_decimal(bool on) {
    decimal_ = on;
    return *this;
  }

  const std::string& payload() const { return out_; }
  std::string Framed() const { return FrameTelegram(dialect_, out_); }

 private:
  ColaWriter& Unsigned(uint64_t v, int width);
  ColaWriter& Signed(int64_t v, int width);
  void Separate();

  const Dialect dialect_;
  std::string out_;
  bool first_value_ = true;
  bool decimal_ = false;
};

}  // namespace legd::sick
