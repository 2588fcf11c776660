#include "drivers/hokuyo/scip_framer.h"

namespace legd::hokuyo {
namespace {

bool Printable(char c) { return c >= 0x20 && c <= 0x7E; }

}  // namespace

void ScipFramer::Append(absl::Span<const uint8_t> bytes) {
  // Compact once the consumed head outweighs what is left, so that the
  // buffer neither grows without bound nor is moved on every block.
  if (start_ > 0 && start_ >= buf_.size() - start_) {
    buf_.erase(0, start_);
    start_ = 0;
  }
  buf_.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  // No empty line within any reply's size: the stream is garbage, or a
  // reply lost its end. Keep the last byte, which may start the next "\n\n".
  if (buffered() > kMaxBlock && buf_.find("\n\n", start_) == std::string::npos)
    Drop(buffered() - 1);
}

std::string ScipFramer::TakeBuffered() {
  std::string rest = buf_.substr(start_);
  buf_.clear();
  start_ = 0;
  return rest;
}

void ScipFramer::Drop(size_t n) {
  ++resyncs_;
  skipped_ += n;
  start_ += n;
}

bool ScipFramer::Next(std::string* block) {
  for (;;) {
    // Line feeds before an echo are the tail of a torn reply, or a reply
    // to a command sent as an empty line: nothing to parse.
    size_t lead = start_;
    while (lead < buf_.size() && buf_[lead] == '\n') ++lead;
    if (lead > start_) {
      skipped_ += lead - start_;
      start_ = lead;
    }
    const size_t end = buf_.find("\n\n", start_);
    if (end == std::string::npos) return false;
    const size_t echo_end = buf_.find('\n', start_);
    size_t cut = start_;
    for (size_t i = start_; i < echo_end; ++i) {
      if (!Printable(buf_[i])) cut = i + 1;
    }
    if (cut > start_) {
      Drop(cut - start_);
      continue;  // what is left of the line may still be an echo
    }
    block->assign(buf_, start_, end + 2 - start_);
    start_ = end + 2;
    return true;
  }
}

}  // namespace legd::hokuyo
