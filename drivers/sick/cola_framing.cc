#include "drivers/sick/cola_framing.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace legd::sick {
namespace {

constexpr uint8_t kStx = 0x02;
constexpr uint8_t kEtx = 0x03;
constexpr size_t kColaBHeader = 8;  // magic + length
// Bounds the buffer when a peer sends garbage without end: room for one
// whole telegram of the largest size behind a torn one.
constexpr size_t kMaxBuffered = 2 * kMaxTelegramSize + 16;

uint32_t BigEndian32(const std::deque<uint8_t>& b, size_t o) {
  return static_cast<uint32_t>(b[o]) << 24 | static_cast<uint32_t>(b[o + 1]) << 16 |
         static_cast<uint32_t>(b[o + 2]) << 8 | static_cast<uint32_t>(b[o + 3]);
}

}  // namespace

const char* DialectName(Dialect dialect) {
  return dialect == Dialect::kColaA ? "CoLa-A" : "CoLa-B";
}

uint8_t ColaBChecksum(absl::Span<const uint8_t> payload) {
  uint8_t x = 0;
  for (uint8_t b : payload) x ^= b;
  return x;
}

std::string FrameTelegram(Dialect dialect, absl::Span<const uint8_t> payload) {
  std::string out;
  if (dialect == Dialect::kColaA) {
    out.reserve(payload.size() + 2);
    out.push_back(static_cast<char>(kStx));
    out.append(payload.begin(), payload.end());
    out.push_back(static_cast<char>(kEtx));
    return out;
  }
  const uint32_t n = static_cast<uint32_t>(payload.size());
  out.reserve(payload.size() + kColaBHeader + 1);
  out.append(4, static_cast<char>(kStx));
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((n >> shift) & 0xFF));
  out.append(payload.begin(), payload.end());
  out.push_back(static_cast<char>(ColaBChecksum(payload)));
  return out;
}

std::string FrameTelegram(Dialect dialect, const std::string& payload) {
  return FrameTelegram(
      dialect,
      absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(payload.data()), payload.size()));
}

void ColaFramer::Append(absl::Span<const uint8_t> bytes) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  if (buf_.size() > kMaxBuffered) {
    ++oversized_;
    Reject(buf_.size() - kMaxBuffered, "more bytes buffered than any telegram holds");
  }
}

void ColaFramer::Reject(size_t n, const std::string& why) {
  searching_ = false;  // a new run of skipped bytes, with this reason
  Skip(n, why);
}

void ColaFramer::Skip(size_t n, const std::string& why) {
  const bool first = !searching_;
  if (first) {
    ++resyncs_;
    searching_ = true;
  }
  // The reason a run of skipped bytes began; a rejected telegram's reason
  // (Reject) is kept over the garbage search that follows it.
  if (first) last_error_ = why;
  skipped_ += n;
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(n));
  scanned_ = 0;
}

bool ColaFramer::Next(std::string* payload) {
  return dialect_ == Dialect::kColaA ? NextA(payload) : NextB(payload);
}

bool ColaFramer::NextA(std::string* payload) {
  for (;;) {
    if (buf_.empty()) return false;
    if (buf_[0] != kStx) {
      const auto stx = std::find(buf_.begin(), buf_.end(), kStx);
      Skip(static_cast<size_t>(stx - buf_.begin()), "bytes before STX");
      continue;
    }
    // Resume where the previous call stopped looking: a large telegram
    // arriving in small pieces is searched once, not once per piece.
    size_t i = std::max<size_t>(scanned_, 1);
    while (i < buf_.size() && buf_[i] != kEtx && buf_[i] != kStx) ++i;
    if (i == buf_.size()) {
      scanned_ = i;
      if (i > kMaxTelegramSize + 1) {
        ++oversized_;
        Reject(i, absl::StrCat("CoLa-A telegram longer than ", kMaxTelegramSize, " bytes"));
      }
      return false;
    }
    if (buf_[i] == kStx) {  // the telegram before was torn: start afresh here
      Reject(i, "STX inside a CoLa-A telegram (torn telegram)");
      continue;
    }
    if (i == 1) {
      Skip(2, "empty CoLa-A telegram");
      continue;
    }
    payload->assign(buf_.begin() + 1, buf_.begin() + static_cast<long>(i));
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(i) + 1);
    scanned_ = 0;
    searching_ = false;
    return true;
  }
}

bool ColaFramer::NextB(std::string* payload) {
  for (;;) {
    size_t magic = 0;
    while (magic < 4 && magic < buf_.size() && buf_[magic] == kStx) ++magic;
    if (magic < 4) {
      if (magic == buf_.size()) return false;  // a magic may still be arriving
      Skip(1, "bytes before the CoLa-B magic");
      continue;
    }
    if (buf_.size() < kColaBHeader) return false;
    const uint32_t length = BigEndian32(buf_, 4);
    if (length == 0 || length > kMaxTelegramSize) {
      ++oversized_;
      Reject(1, absl::StrCat("CoLa-B length ", length, " outside 1..", kMaxTelegramSize));
      continue;
    }
    if (buf_.size() < kColaBHeader + length + 1) return false;
    uint8_t x = 0;
    const auto begin = buf_.begin() + kColaBHeader;
    const auto end = begin + static_cast<long>(length);
    for (auto it = begin; it != end; ++it) x ^= *it;
    if (x != *end) {
      ++bad_checksums_;
      Reject(1, absl::StrCat("CoLa-B checksum 0x", absl::Hex(*end, absl::kZeroPad2),
                             ", XOR of the payload is 0x", absl::Hex(x, absl::kZeroPad2)));
      continue;
    }
    payload->assign(begin, end);
    buf_.erase(buf_.begin(), end + 1);
    searching_ = false;
    return true;
  }
}

}  // namespace legd::sick
