#include "drivers/bag/cdr_reader.h"

#include <algorithm>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace legd::bag {
namespace {

constexpr size_t kHeaderBytes = 4;
constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// The encapsulation identifiers of plain (final) CDR (OMG DDS-XTypes 1.3,
// 7.6.3.1.2): {big-endian?, maximum alignment}.
struct Encapsulation {
  uint8_t id;
  bool little_endian;
  size_t max_align;
};
constexpr Encapsulation kEncapsulations[] = {
    {0x00, false, 8},  // CDR_BE
    {0x01, true, 8},   // CDR_LE
    {0x06, false, 4},  // CDR2_BE
    {0x07, true, 4},   // CDR2_LE
};

}  // namespace

CdrReader::CdrReader(absl::Span<const uint8_t> message) {
  if (message.size() < kHeaderBytes) {
    status_ =
        absl::DataLossError(absl::StrCat("CDR message of ", message.size(),
                                         " bytes is shorter than its 4-byte encapsulation header"));
    return;
  }
  const Encapsulation* found = nullptr;
  if (message[0] == 0) {
    for (const Encapsulation& e : kEncapsulations) {
      if (e.id == message[1]) found = &e;
    }
  }
  if (found == nullptr) {
    status_ = absl::DataLossError(
        absl::StrCat("CDR encapsulation 0x", absl::Hex(message[0], absl::kZeroPad2),
                     absl::Hex(message[1], absl::kZeroPad2),
                     " is not plain CDR (0x0000, 0x0001, 0x0006 or 0x0007)"));
    return;
  }
  little_endian_ = found->little_endian;
  max_align_ = found->max_align;
  body_ = message.subspan(kHeaderBytes);
}

void CdrReader::Fail(const char* what, const std::string& problem) {
  if (status_.ok()) status_ = absl::DataLossError(absl::StrCat(what, ": ", problem));
}

bool CdrReader::Need(const char* what, size_t bytes) {
  if (!status_.ok()) return false;
  if (bytes > body_.size() - at_) {
    Fail(what, absl::StrCat("needs ", bytes, " bytes at byte ", at_ + kHeaderBytes, " of a ",
                            body_.size() + kHeaderBytes, "-byte message"));
    return false;
  }
  return true;
}

bool CdrReader::Align(const char* what, size_t size) {
  const size_t align = std::min(size, max_align_);
  const size_t pad = (align - at_ % align) % align;
  if (!Need(what, pad)) return false;
  at_ += pad;
  return true;
}

template <typename T>
T CdrReader::Read(const char* what) {
  static_assert(sizeof(T) == 4 || sizeof(T) == 8);
  if (!Align(what, sizeof(T)) || !Need(what, sizeof(T))) return T{};
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, body_.data() + at_, sizeof(T));
  at_ += sizeof(T);
  // The host is little-endian or big-endian; the message says which it is.
  if (little_endian_ != kHostLittleEndian) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

template uint32_t CdrReader::Read<uint32_t>(const char*);
template int32_t CdrReader::Read<int32_t>(const char*);
template float CdrReader::Read<float>(const char*);
template double CdrReader::Read<double>(const char*);

std::string CdrReader::String(const char* what) {
  const uint32_t length = U32(what);
  if (!status_.ok()) return {};
  if (length == 0) return {};  // some writers leave out the NUL of an empty string
  if (!Need(what, length)) return {};
  const char* chars = reinterpret_cast<const char*>(body_.data() + at_);
  if (chars[length - 1] != '\0') {
    Fail(what, absl::StrCat("string of ", length, " bytes at byte ", at_ + kHeaderBytes,
                            " does not end in NUL"));
    return {};
  }
  at_ += length;
  return std::string(chars, length - 1);
}

uint32_t CdrReader::SequenceLength(const char* what, size_t element_size) {
  const uint32_t count = U32(what);
  if (!status_.ok()) return 0;
  if (count == 0) return 0;
  // Elements start aligned; the padding before them is at most 7 bytes.
  const size_t left = body_.size() - at_;
  if (element_size > 0 && count > left / element_size) {
    Fail(what, absl::StrCat("sequence of ", count, " elements of ", element_size, " bytes at byte ",
                            at_ + kHeaderBytes, " is longer than the ", left, " bytes left"));
    return 0;
  }
  return count;
}

void CdrReader::F32Array(const char* what, size_t count, float* out) {
  if (count == 0) return;
  if (!Align(what, 4) || count > (body_.size() - at_) / 4) {
    Fail(what,
         absl::StrCat(count, " float32 values at byte ", at_ + kHeaderBytes, " run past the end"));
    return;
  }
  const bool swap = little_endian_ != kHostLittleEndian;
  for (size_t i = 0; i < count; ++i) {
    uint8_t bytes[4];
    std::memcpy(bytes, body_.data() + at_ + 4 * i, 4);
    if (swap) std::reverse(bytes, bytes + 4);
    std::memcpy(out + i, bytes, 4);
  }
  at_ += 4 * count;
}

void CdrReader::SkipF64(const char* what, size_t count) {
  if (count == 0) return;
  if (!Align(what, 8) || count > (body_.size() - at_) / 8) {
    Fail(what,
         absl::StrCat(count, " float64 values at byte ", at_ + kHeaderBytes, " run past the end"));
    return;
  }
  at_ += 8 * count;
}

}  // namespace legd::bag
