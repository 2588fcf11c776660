#include "drivers/r2000/stream_framer.h"

#include "drivers/r2000/scan_packet.h"

namespace legd::r2000 {
namespace {

// Bounds the buffer when a peer sends garbage without end.
constexpr size_t kMaxBuffered = 4 * kMaxPacketSize;

uint32_t U32(const std::deque<uint8_t>& b, size_t o) {
  return static_cast<uint32_t>(b[o]) | static_cast<uint32_t>(b[o + 1]) << 8 |
         static_cast<uint32_t>(b[o + 2]) << 16 | static_cast<uint32_t>(b[o + 3]) << 24;
}
uint16_t U16(const std::deque<uint8_t>& b, size_t o) {
  return static_cast<uint16_t>(b[o] | b[o + 1] << 8);
}

}  // namespace

void StreamFramer::Append(absl::Span<const uint8_t> bytes) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  if (buf_.size() > kMaxBuffered) Skip(buf_.size() - kMaxBuffered);
}

void StreamFramer::Skip(size_t n) {
  if (!searching_) {
    ++resyncs_;
    searching_ = true;
  }
  skipped_ += n;
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(n));
}

bool StreamFramer::Next(std::vector<uint8_t>* packet) {
  while (buf_.size() >= 4) {
    const bool magic = buf_[0] == 0x5C && buf_[1] == 0xA2 && buf_[3] == 0x00 &&
                       (buf_[2] == 0x41 || buf_[2] == 0x42 || buf_[2] == 0x43);
    if (!magic) {
      Skip(1);
      continue;
    }
    if (buf_.size() < kMinHeaderSize) return false;
    const uint32_t size = U32(buf_, 4);
    const uint16_t header = U16(buf_, 8);
    const uint16_t points = U16(buf_, 40);
    const size_t bpp = BytesPerPoint(static_cast<PacketType>(buf_[2]));
    if (size > kMaxPacketSize || header < kMinHeaderSize || header > size ||
        header + static_cast<size_t>(points) * bpp > size) {
      Skip(1);
      continue;
    }
    if (buf_.size() < size) return false;
    packet->assign(buf_.begin(), buf_.begin() + size);
    buf_.erase(buf_.begin(), buf_.begin() + size);
    searching_ = false;
    return true;
  }
  return false;
}

}  // namespace legd::r2000
