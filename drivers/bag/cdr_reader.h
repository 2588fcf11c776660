#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/types/span.h"

namespace legd::bag {

// Reads one CDR-serialised ROS 2 message (the rmw's wire and rosbag2's
// storage format) field by field over its bytes.
//
// The message starts with a 4-byte encapsulation header: 0x00 0x00 is
// big-endian and 0x00 0x01 little-endian plain CDR (XCDR1, what every ROS 2
// rmw writes by default), 0x00 0x06 / 0x00 0x07 the same in XCDR2 plain
// form; the other two bytes are options and ignored. Primitives are aligned
// to their size counted from the end of the header, at most to 8 bytes in
// XCDR1 and 4 in XCDR2. A string is a uint32 length that counts its
// terminating NUL, then the characters and the NUL; a sequence a uint32
// count and its elements; a fixed array its elements only.
//
// The first failure sticks: later reads return 0 and nothing is read past
// the end, so a decoder reads a whole message and checks status() once.
class CdrReader {
 public:
  explicit CdrReader(absl::Span<const uint8_t> message);

  uint32_t U32(const char* what) { return Read<uint32_t>(what); }
  int32_t I32(const char* what) { return Read<int32_t>(what); }
  float F32(const char* what) { return Read<float>(what); }
  double F64(const char* what) { return Read<double>(what); }
  std::string String(const char* what);
  // A sequence's length, checked to fit what is left at `element_size`
  // bytes per element (so that a corrupt count allocates nothing).
  uint32_t SequenceLength(const char* what, size_t element_size);
  // `count` float32 values (of a sequence or a fixed array) into `out`.
  void F32Array(const char* what, size_t count, float* out);
  // Skips `count` float64 values (e.g. a covariance this reader ignores).
  void SkipF64(const char* what, size_t count);

  const absl::Status& status() const { return status_; }
  bool ok() const { return status_.ok(); }
  // Bytes of the message after the encapsulation header.
  size_t position() const { return at_; }

 private:
  template <typename T>
  T Read(const char* what);
  bool Align(const char* what, size_t size);
  bool Need(const char* what, size_t bytes);
  void Fail(const char* what, const std::string& problem);

  absl::Span<const uint8_t> body_;  // after the encapsulation header
  bool little_endian_ = true;
  size_t max_align_ = 8;
  size_t at_ = 0;
  absl::Status status_;
};

}  // namespace legd::bag
