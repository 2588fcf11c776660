#include "server/recording/frame_recorder.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/time/time.h"

namespace legd::recording {
namespace {

// The recorder's own entry in GetStatus.
constexpr char kComponent[] = "recording";

}  // namespace

FrameRecorder::FrameRecorder(const v1::DaemonConfig& config, const Clock* clock,
                             rpc::LivePublisher* hub, daemon::ComponentRegistry* components,
                             McapRecorder* recorder)
    : clock_(clock),
      components_(components),
      recorder_(recorder),
      feeds_(config, clock, hub, components) {}

FrameRecorder::~FrameRecorder() { Stop().IgnoreError(); }

std::string ExpandRecordingPath(const std::string& path, absl::Time start) {
  return absl::StrReplaceAll(
      path, {{"{time}", absl::FormatTime("%Y%m%dT%H%M%SZ", start, absl::UTCTimeZone())}});
}

absl::Status FrameRecorder::Start(const v1::RecordingConfig& requested) {
  v1::RecordingConfig config = requested;
  config.set_path(ExpandRecordingPath(requested.path(), clock_->Now()));
  // What a recording that ended by itself may have left subscribed.
  feeds_.Unsubscribe();
  auto ended = [this](const absl::Status& why) {
    feeds_.Unsubscribe();
    components_->Set(kComponent, v1::COMPONENT_STATE_FAILED, std::string(why.message()));
  };
  if (absl::Status s =
          recorder_->Start(config, RecordingChannels(config.foxglove_channels()), ended);
      !s.ok()) {
    // A second start leaves the running recording as it is.
    if (!recorder_->recording())
      components_->Set(kComponent, v1::COMPONENT_STATE_FAILED, std::string(s.message()));
    return s;
  }
  components_->Set(kComponent, v1::COMPONENT_STATE_RUNNING,
                   absl::StrCat("recording to ", config.path()));
  const absl::Status subscribed = feeds_.Subscribe(
      config.foxglove_channels(),
      [this](size_t bytes, MessageJob job) { recorder_->Enqueue(bytes, std::move(job)); });
  // The hub refuses subscribers once the daemon is stopping: nothing more
  // would be recorded.
  if (!subscribed.ok()) {
    Stop().IgnoreError();
    return subscribed;
  }
  // A recording that failed at once may have ended before the feeds were
  // there to be taken off.
  if (!recorder_->recording()) feeds_.Unsubscribe();
  return absl::OkStatus();
}

absl::Status FrameRecorder::Stop() {
  const bool was_recording = recorder_->recording();
  feeds_.Unsubscribe();
  absl::Status s = recorder_->Stop();
  if (was_recording && s.ok()) {
    const McapRecorder::Status st = recorder_->status();
    components_->Set(
        kComponent, v1::COMPONENT_STATE_STOPPED,
        absl::StrCat("recorded ", st.messages, " messages in ", st.files, " file(s) at ", st.path));
  }
  return s;
}

}  // namespace legd::recording
