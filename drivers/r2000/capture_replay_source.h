#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "base/source_uri.h"
#include "drivers/r2000/scan_packet.h"
#include "drivers/source/replay_source.h"
#include "drivers/source/source_registry.h"

namespace legd::r2000 {

// Replays an R2000 capture (capture://FILE?loop=true&rate=1.0) through the
// real scan assembler, packet by packet at the recorded pace (the sensor's
// packet timestamps, divided by `rate`), once or in a loop so that a client
// that subscribes late still sees scans. Scans are stamped with replay time,
// which keeps increasing across loops.
class CaptureReplaySource final : public source::ReplaySource {
 public:
  struct Options {
    std::string path;
    bool loop = false;
    double rate = 1.0;
  };
  // capture://FILE[?loop=BOOL&rate=X] into the typed options.
  static absl::StatusOr<v1::CaptureSourceConfig> ConfigFromUri(const SourceUri& uri);
  // Reads and checks the whole capture now (captures are small), so a bad
  // one stops start-up: NOT_FOUND, or INVALID_ARGUMENT naming the problem.
  static absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> Create(
      const v1::CaptureSourceConfig& config, source::SourceContext context);

  CaptureReplaySource(Options options, std::vector<ScanPacket> packets, FrameCallback on_frame,
                      StateCallback on_state)
      : source::ReplaySource(std::move(on_frame), std::move(on_state)),
        options_(std::move(options)),
        packets_(std::move(packets)) {}
  ~CaptureReplaySource() override { Stop(); }

 private:
  void Run() override;
  const Options options_;
  const std::vector<ScanPacket> packets_;
};

}  // namespace legd::r2000
