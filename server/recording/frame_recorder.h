#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "base/rigid2.h"
#include "legd/v1/config.pb.h"
#include "server/daemon/component_registry.h"
#include "server/recording/channel_feeds.h"
#include "server/recording/mcap_recorder.h"
#include "server/rpc/live_publisher.h"

namespace legd::recording {

// `path` with "{time}" replaced by `start` in UTC (20261224T231500Z), so a
// daemon restarted with the same --record starts a new recording rather
// than meeting its last one (legd never overwrites).
std::string ExpandRecordingPath(const std::string& path, absl::Time start);

// Records what the daemon publishes: while recording, its ChannelFeeds
// hand each frame and state change to the McapRecorder, which converts and
// writes it on its own thread. Thread-safe.
class FrameRecorder {
 public:
  // `hub`, `components`, `recorder` outlive this. `config`: the robot (its
  // frames and LiDAR mountings) and the stop zone's size.
  // `clock`: when component changes are logged.
  FrameRecorder(const v1::DaemonConfig& config, const Clock* clock, rpc::LivePublisher* hub,
                daemon::ComponentRegistry* components, McapRecorder* recorder);
  ~FrameRecorder();

  // Starts recording as `config` says (validated; "{time}" in its path
  // expanded), beginning with every component's state. FAILED_PRECONDITION while recording; the
  // file's errors name it.
  absl::Status Start(const v1::RecordingConfig& config);
  // Stops and finishes the file; the recording's final status.
  absl::Status Stop();
  McapRecorder::Status status() const { return recorder_->status(); }
  // Daemon.UpdateConfig: the stop zone recorded from now on.
  void SetFollowing(const v1::FollowingConfig& following) { feeds_.SetFollowing(following); }

 private:
  const Clock* clock_;
  daemon::ComponentRegistry* components_;
  McapRecorder* recorder_;
  ChannelFeeds feeds_;
};

}  // namespace legd::recording
