#pragma once

#include <cstdint>
#include <string>

#include "absl/types/span.h"

namespace legd::hokuyo {

// Cuts the sensor's TCP byte stream, which arrives in pieces of any size,
// into whole reply blocks: everything up to and including the empty line
// that ends every SCIP reply ("\n\n", §C1; one read may hold several
// replies or half of one, pitfall §C11.4). Splitting there is safe because
// no payload or sum character is a line feed.
//
// Garbage is dropped here where it can be told by its bytes: a block's
// first line is the echo, plain ASCII, so anything up to the last byte
// that is not printable ASCII in it is thrown away. Printable garbage
// glued to an echo is left for the stream, which knows which echo it
// expects (HokuyoStream). A buffer that grows past any reply's size
// without an empty line is dropped too. Each drop counts as one resync.
class ScipFramer {
 public:
  // The largest block kept: an ME reply of all 1440 steps is about 9 kB.
  static constexpr size_t kMaxBlock = 32 * 1024;

  void Append(absl::Span<const uint8_t> bytes);
  // The next whole block, or false when more bytes are needed.
  bool Next(std::string* block);

  uint64_t resyncs() const { return resyncs_; }
  uint64_t skipped_bytes() const { return skipped_; }
  size_t buffered() const { return buf_.size() - start_; }
  // Everything not yet returned as a block, for whoever reads on.
  std::string TakeBuffered();

 private:
  void Drop(size_t n);
  std::string buf_;
  size_t start_ = 0;  // bytes before it are consumed (compacted now and then)
  uint64_t resyncs_ = 0;
  uint64_t skipped_ = 0;
};

}  // namespace legd::hokuyo
