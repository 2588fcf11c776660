#pragma once

#include <string>

#include "absl/status/status.h"
#include "drivers/source/replay_source.h"
#include "drivers/source/source_registry.h"
#include "legd/v1/sources.pb.h"

namespace legd::mcap_replay {

// Replays a legd recording (mcap://PATH.mcap?rate=&sensor=): its scans
// with their odometry poses, at their recorded spacing divided by `rate`,
// through today's pipeline. Reads as it goes, on the source thread.
class McapReplaySource final : public source::ReplaySource {
 public:
  McapReplaySource(v1::McapSourceConfig config, FrameCallback on_frame, StateCallback on_state)
      : source::ReplaySource(std::move(on_frame), std::move(on_state)),
        config_(std::move(config)) {}
  ~McapReplaySource() override { Stop(); }

 private:
  void Run() override;
  const v1::McapSourceConfig config_;
};

// mcap://PATH[?rate=1.0&sensor=NAME].
absl::Status RegisterMcapSource(source::SourceRegistry* registry);

}  // namespace legd::mcap_replay
