#include "drivers/sick/cola_writer.h"

#include <cstring>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace legd::sick {

ColaWriter::ColaWriter(Dialect dialect, absl::string_view type, absl::string_view name)
    : dialect_(dialect), out_(absl::StrCat(type, " ", name)) {}

void ColaWriter::Separate() {
  if (dialect_ == Dialect::kColaA || first_value_) out_.push_back(' ');
  first_value_ = false;
}

ColaWriter& ColaWriter::TrailingSpace() {
  if (first_value_) Separate();
  return *this;
}

ColaWriter& ColaWriter::Unsigned(uint64_t v, int width) {
  Separate();
  if (dialect_ == Dialect::kColaB) {
    for (int shift = 8 * (width - 1); shift >= 0; shift -= 8)
      out_.push_back(static_cast<char>((v >> shift) & 0xFF));
  } else if (decimal_) {
    absl::StrAppend(&out_, "+", v);
  } else {
    absl::StrAppend(&out_, absl::AsciiStrToUpper(absl::StrCat(absl::Hex(v))));
  }
  return *this;
}

ColaWriter& ColaWriter::Signed(int64_t v, int width) {
  if (dialect_ == Dialect::kColaA && decimal_) {
    Separate();
    absl::StrAppend(&out_, v < 0 ? "" : "+", v);
    return *this;
  }
  const uint64_t mask = width >= 8 ? ~uint64_t{0} : (uint64_t{1} << (8 * width)) - 1;
  return Unsigned(static_cast<uint64_t>(v) & mask, width);
}

ColaWriter& ColaWriter::Float(float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  Separate();
  if (dialect_ == Dialect::kColaB) {
    for (int shift = 24; shift >= 0; shift -= 8)
      out_.push_back(static_cast<char>((bits >> shift) & 0xFF));
  } else {
    // Eight digits always: the devices send 3F800000 and 00000000.
    absl::StrAppend(&out_, absl::AsciiStrToUpper(absl::StrCat(absl::Hex(bits, absl::kZeroPad8))));
  }
  return *this;
}

ColaWriter& ColaWriter::String(absl::string_view s) {
  const bool decimal = decimal_;
  decimal_ = false;  // lengths are hex in every capture
  U16(static_cast<uint16_t>(s.size()));
  decimal_ = decimal;
  if (s.empty()) return *this;
  if (dialect_ == Dialect::kColaA) out_.push_back(' ');
  out_.append(s.data(), s.size());
  return *this;
}

ColaWriter& ColaWriter::Fixed(absl::string_view s) {
  Separate();
  out_.append(s.data(), s.size());
  return *this;
}

}  // namespace legd::sick
