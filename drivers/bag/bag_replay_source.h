#pragma once

#include "absl/status/status.h"
#include "drivers/bag/annotated_bag.h"
#include "drivers/source/replay_source.h"
#include "drivers/source/source_registry.h"

namespace legd::bag {

// Replays a recorded ROS 1 or ROS 2 bag (bag://PATH?topic=&rate=): scans at their
// recorded spacing divided by `rate`, each with its odometry pose and ground
// truth. Loading happens on the source thread, so Start returns at once.
class BagReplaySource final : public source::ReplaySource {
 public:
  BagReplaySource(BagUri uri, FrameCallback on_frame, StateCallback on_state)
      : source::ReplaySource(std::move(on_frame), std::move(on_state)), uri_(std::move(uri)) {}
  ~BagReplaySource() override { Stop(); }

 private:
  void Run() override;
  const BagUri uri_;
};

// bag://PATH[?topic=/scan&rate=1.0].
absl::Status RegisterBagSource(source::SourceRegistry* registry);

}  // namespace legd::bag
