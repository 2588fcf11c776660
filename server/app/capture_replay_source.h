#pragma once

#include <vector>

#include "drivers/r2000/scan_packet.h"
#include "server/app/replay_source.h"

namespace legd {

// Replays an R2000 capture (capture://FILE?loop=true&rate=1.0) through the
// real scan assembler, packet by packet at the recorded pace (the sensor's
// packet timestamps, divided by `rate`), once or in a loop so that a client
// that subscribes late still sees scans. Scans are stamped with replay time,
// which keeps increasing across loops.
class CaptureReplaySource final : public ReplaySource {
 public:
  struct Options {
    std::string path;
    bool loop = false;
    double rate = 1.0;
  };
  CaptureReplaySource(Options options, std::vector<r2000::ScanPacket> packets,
                      FrameCallback on_frame, StateCallback on_state)
      : ReplaySource(std::move(on_frame), std::move(on_state)),
        options_(std::move(options)),
        packets_(std::move(packets)) {}
  ~CaptureReplaySource() override { Stop(); }

 private:
  void Run() override;
  const Options options_;
  const std::vector<r2000::ScanPacket> packets_;
};

}  // namespace legd
