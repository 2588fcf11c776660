#include "tests/testing/mcap_read.h"

#include "mcap/reader.hpp"

namespace legd::testing {

size_t McapContents::Count(const std::string& topic) const { return On(topic).size(); }

std::vector<const McapContents::Message*> McapContents::On(const std::string& topic) const& {
  std::vector<const Message*> out;
  for (const Message& m : messages) {
    if (m.topic == topic) out.push_back(&m);
  }
  return out;
}

McapContents ReadMcap(const std::string& path) {
  McapContents c;
  mcap::McapReader reader;
  if (const auto s = reader.open(path); !s.ok()) {
    c.problems.push_back(s.message);
    return c;
  }
  c.opened = true;
  const auto summary = reader.readSummary(mcap::ReadSummaryMethod::NoFallbackScan);
  c.has_summary = summary.ok();
  if (!c.has_summary) {
    c.problems.push_back("summary: " + summary.message);
    const auto scanned = reader.readSummary(
        mcap::ReadSummaryMethod::ForceScan,
        [&](const mcap::Status& p) { c.problems.push_back("scan: " + p.message); });
    if (!scanned.ok()) c.problems.push_back("scan: " + scanned.message);
  }
  for (const auto& [id, channel] : reader.channels()) {
    const auto schema = reader.schema(channel->schemaId);
    c.channels[channel->topic] = schema != nullptr ? schema->name : "";
  }
  auto view = reader.readMessages([&](const mcap::Status& p) { c.problems.push_back(p.message); });
  for (const auto& m : view) {
    c.messages.push_back(
        {m.channel->topic, m.schema != nullptr ? m.schema->name : "", m.message.logTime,
         m.message.publishTime,
         std::string(reinterpret_cast<const char*>(m.message.data), m.message.dataSize)});
  }
  reader.close();
  return c;
}

}  // namespace legd::testing
