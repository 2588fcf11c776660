// libFuzzer target: legd's recordings read back (drivers/mcap). The input
// is tried twice: as a whole file (the MCAP reader on arbitrary bytes, as
// a damaged or foreign file would give it), and as the payloads of scan
// messages in a well-formed recording (each checked as a fed scan is).

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "drivers/mcap/recorded_scans.h"
#include "legd/v1/perception_service.pb.h"
#include "mcap/writer.hpp"

namespace {

std::string TempPath() {
  static const std::string path =
      "/tmp/legd_recording_fuzzer_" + std::to_string(getpid()) + ".mcap";
  return path;
}

void ReadAll(const std::string& path) {
  auto scans = legd::mcap_replay::RecordedScans::Open(path);
  if (!scans.ok()) return;
  // A bad message is an error; the reader may go on past it.
  for (int i = 0; i < 10000; ++i) {
    auto next = (*scans)->Next();
    if (next.ok() && !next->has_value()) return;
  }
}

void WriteRaw(const uint8_t* data, size_t size) {
  FILE* f = std::fopen(TempPath().c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
}

// The input cut at each 0xff byte into the payloads of /legd/scans messages.
void WriteAsScans(const uint8_t* data, size_t size) {
  mcap::McapWriter writer;
  mcap::McapWriterOptions options("");
  options.compression = mcap::Compression::None;
  if (!writer.open(TempPath(), options).ok()) return;
  mcap::Schema schema("legd.v1.Scan", "protobuf", std::string());
  writer.addSchema(schema);
  mcap::Channel channel("/legd/scans", "protobuf", schema.id);
  writer.addChannel(channel);
  size_t start = 0;
  for (size_t i = 0; i <= size; ++i) {
    if (i < size && data[i] != 0xff) continue;
    mcap::Message m;
    m.channelId = channel.id;
    m.logTime = i;
    m.publishTime = i;
    m.data = reinterpret_cast<const std::byte*>(data + start);
    m.dataSize = i - start;
    (void)writer.write(m);
    start = i + 1;
  }
  writer.close();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  WriteRaw(data, size);
  ReadAll(TempPath());
  WriteAsScans(data, size);
  ReadAll(TempPath());
  std::remove(TempPath().c_str());
  return 0;
}
