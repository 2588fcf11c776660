#pragma once

#include "server/app/replay_source.h"

namespace legd {

// Replays a recorded ROS 1 bag (bag://PATH?topic=&rate=): scans at their
// recorded spacing divided by `rate`, each with its odometry pose and ground
// truth. Loading happens on the source thread, so Start returns at once.
class BagReplaySource final : public ReplaySource {
 public:
  BagReplaySource(drivers::BagUri uri, FrameCallback on_frame, StateCallback on_state)
      : ReplaySource(std::move(on_frame), std::move(on_state)), uri_(std::move(uri)) {}
  ~BagReplaySource() override { Stop(); }

 private:
  void Run() override;
  const drivers::BagUri uri_;
};

}  // namespace legd
