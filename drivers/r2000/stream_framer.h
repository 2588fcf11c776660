#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "absl/types/span.h"

namespace legd::r2000 {

// Cuts a TCP byte stream into whole scan-data packets (device-protocols.md
// §A9): finds "5C A2 <41|42|43> 00", waits for the header and then for
// packet_size bytes, and checks header_size and the point count against the
// size. Anything that fails a check costs one byte and a new search, so
// garbage and torn packets are skipped and counted, never fatal.
class StreamFramer {
 public:
  void Append(absl::Span<const uint8_t> bytes);
  // The next whole packet, or false when more bytes are needed.
  bool Next(std::vector<uint8_t>* packet);

  uint64_t resyncs() const { return resyncs_; }        // times the stream was re-searched
  uint64_t skipped_bytes() const { return skipped_; }  // bytes thrown away
  size_t buffered() const { return buf_.size(); }

 private:
  void Skip(size_t n);
  std::deque<uint8_t> buf_;
  uint64_t resyncs_ = 0;
  uint64_t skipped_ = 0;
  bool searching_ = false;
};

}  // namespace legd::r2000
