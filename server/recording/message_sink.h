#pragma once

#include <cstdint>
#include <functional>
#include <string_view>

namespace legd::recording {

// Where the messages of legd's channels go (RecordingChannels' order): a
// recording's file, or the Foxglove connection's clients.
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual void Write(size_t channel, uint64_t log_time_ns, uint64_t publish_time_ns,
                     std::string_view data) = 0;
};

// A frame (or a state change) still to be turned into its messages, run
// off the scan thread.
using MessageJob = std::function<void(MessageSink& out)>;

}  // namespace legd::recording
