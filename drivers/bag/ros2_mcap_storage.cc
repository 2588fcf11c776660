#include "drivers/bag/ros2_mcap_storage.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "mcap/reader.hpp"

namespace legd::bag {

absl::Status ReadMcapStorage(const std::string& path, const std::set<std::string>& topics,
                             const Ros2RecordCallback& on_record) {
  mcap::McapReader reader;
  if (const mcap::Status s = reader.open(path); !s.ok()) {
    return absl::DataLossError(absl::StrCat(path, ": not a readable MCAP file: ", s.message));
  }
  absl::Status problem;
  auto noted = [&](const mcap::Status& s) {
    if (problem.ok()) problem = absl::DataLossError(absl::StrCat(path, ": ", s.message));
  };
  mcap::ReadMessageOptions options;
  options.readOrder = mcap::ReadMessageOptions::ReadOrder::LogTimeOrder;
  options.topicFilter = [&](std::string_view topic) {
    return topics.count(std::string(topic)) > 0;
  };
  uint64_t number = 0;
  auto view = reader.readMessages(noted, options);
  for (auto it = view.begin(); it != view.end() && problem.ok(); ++it) {
    const mcap::MessageView& m = *it;
    ++number;
    if (m.channel->messageEncoding != "cdr" || m.schema == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ": topic ", m.channel->topic, " is encoded as '", m.channel->messageEncoding,
          "', not CDR: not a ROS 2 bag (legd's own recordings replay with mcap://)"));
    }
    Ros2Record record;
    record.topic = &m.channel->topic;
    record.type = &m.schema->name;
    record.time_ns = static_cast<int64_t>(m.message.logTime);
    record.number = number;
    record.data =
        absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(m.message.data), m.message.dataSize);
    RETURN_IF_ERROR(on_record(record));
  }
  reader.close();
  return problem;
}

}  // namespace legd::bag
