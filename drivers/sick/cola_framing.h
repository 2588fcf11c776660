#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"

namespace legd::sick {

// The two framings of SICK's SOPAS "CoLa" protocol (device-protocols.md
// §D1-D2). The same commands travel in both; the dialect is a device
// setting, independent of the port.
enum class Dialect { kColaA, kColaB };

const char* DialectName(Dialect dialect);

// Bounds a telegram: a TiM or LMS1xx scan is below 10 kB, a multi-echo
// LMS5xx one tens of kB (device-protocols.md §D11.5); anything longer is a
// corrupt length field, not a telegram.
inline constexpr size_t kMaxTelegramSize = 256 * 1024;

// Cuts a TCP byte stream, arriving in arbitrary pieces, into telegram
// payloads (the bytes between the framing: "sSN LMDscandata ...").
//
// CoLa-A: 0x02 + ASCII + 0x03. The payload is text, so it never holds
// either byte: everything before an STX is dropped, and a second STX before
// the ETX starts the telegram afresh (the first was torn).
// CoLa-B: 02 02 02 02, u32 big-endian payload length, payload, XOR of the
// payload. The payload holds any byte, 02 and 03 included, so the framer
// never scans for STX/ETX inside it: it checks the length against
// kMaxTelegramSize and the XOR, and on failure drops one byte and searches
// for the next magic.
//
// Whatever arrives, the framer never crashes and its buffer stays bounded;
// every byte thrown away is counted, and each run of them as one resync.
class ColaFramer {
 public:
  explicit ColaFramer(Dialect dialect) : dialect_(dialect) {}

  void Append(absl::Span<const uint8_t> bytes);
  // The next whole payload, or false when more bytes are needed.
  bool Next(std::string* payload);

  Dialect dialect() const { return dialect_; }
  uint64_t resyncs() const { return resyncs_; }
  uint64_t skipped_bytes() const { return skipped_; }
  uint64_t bad_checksums() const { return bad_checksums_; }  // CoLa-B
  uint64_t oversized() const { return oversized_; }          // length or text past kMaxTelegramSize
  // Why the latest telegram or run of bytes was rejected (empty: none yet).
  const std::string& last_error() const { return last_error_; }
  size_t buffered() const { return buf_.size(); }

 private:
  bool NextA(std::string* payload);
  bool NextB(std::string* payload);
  // Drops n bytes: Skip as part of a search for the next start, Reject for
  // a telegram found wanting (which starts a new resync with its reason).
  void Skip(size_t n, const std::string& why);
  void Reject(size_t n, const std::string& why);

  const Dialect dialect_;
  std::deque<uint8_t> buf_;
  uint64_t resyncs_ = 0, skipped_ = 0, bad_checksums_ = 0, oversized_ = 0;
  bool searching_ = false;
  size_t scanned_ = 0;  // CoLa-A: bytes after the STX already searched for ETX
  std::string last_error_;
};

// The frame around a payload: what a device or the emulator sends.
std::string FrameTelegram(Dialect dialect, absl::Span<const uint8_t> payload);
std::string FrameTelegram(Dialect dialect, const std::string& payload);
// XOR of every byte: the CoLa-B checksum.
uint8_t ColaBChecksum(absl::Span<const uint8_t> payload);

}  // namespace legd::sick
