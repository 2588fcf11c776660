#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace legd::testing {

// What a test finds in an MCAP file, read with the vendored library's
// reader: every message it can reach, and what it complained about.
struct McapContents {
  struct Message {
    std::string topic;
    std::string schema_name;
    uint64_t log_time_ns = 0;
    uint64_t publish_time_ns = 0;
    std::string data;
  };
  bool opened = false;       // a header was read
  bool has_summary = false;  // footer and summary were intact
  std::vector<Message> messages;
  std::vector<std::string> problems;
  // Channels the summary (or a scan of the file) lists: topic -> schema name.
  std::map<std::string, std::string> channels;

  size_t Count(const std::string& topic) const;
  // Pointers into `messages`: not of a temporary.
  std::vector<const Message*> On(const std::string& topic) const&;
  std::vector<const Message*> On(const std::string& topic) && = delete;
};

McapContents ReadMcap(const std::string& path);

}  // namespace legd::testing
