#include "client/status_text.h"

#include <cmath>
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/strip.h"
#include "google/protobuf/util/time_util.h"
#include "proto/proto_json.h"

namespace legd::client {
namespace {

std::string Duration(double seconds) {
  const int64_t s = static_cast<int64_t>(seconds);
  if (s < 60) return absl::StrFormat("%.1fs", seconds);
  if (s < 3600) return absl::StrFormat("%dm%02ds", s / 60, s % 60);
  return absl::StrFormat("%dh%02dm%02ds", s / 3600, (s / 60) % 60, s % 60);
}

}  // namespace

std::string FormatStatus(const v1::GetStatusResponse& st) {
  std::string out;
  absl::StrAppend(&out, "legd ", st.version(), " (", st.git_commit(), "), gRPC ", st.grpc_version(),
                  ", protobuf ", st.protobuf_version(), "\n");
  absl::StrAppend(&out, "up ", Duration(st.uptime_s()), " since ",
                  google::protobuf::util::TimeUtil::ToString(st.start_time()), "\n");
  absl::StrAppend(
      &out, "config    ",
      st.config().config_file().empty() ? "<built-in defaults>" : st.config().config_file(), "\n");
  absl::StrAppend(&out, "gRPC      ", st.config().grpc_listen_address(), "\n");
  absl::StrAppend(&out, "metrics   http://", st.config().metrics_listen_address(), "/metrics\n");
  absl::StrAppend(&out, "components:\n");
  for (const auto& c : st.components()) {
    const std::string state(
        absl::StripPrefix(v1::ComponentState_Name(c.state()), "COMPONENT_STATE_"));
    absl::StrAppend(&out, absl::StrFormat("  %-14s %-9s %s\n", c.name(), state, c.detail()));
  }
  if (st.has_pipeline()) {
    const auto& p = st.pipeline();
    absl::StrAppend(
        &out,
        absl::StrFormat("pipeline  %d scans at %.1f Hz, %d people, classifier %s (%s)",
                        p.scans_total(), p.scan_rate_hz(), p.people(), p.classifier(), p.model()));
    if (!std::isnan(p.mota()))
      absl::StrAppend(&out, absl::StrFormat(", MOTA %.1f%%", 100 * p.mota()));
    absl::StrAppend(&out, "\n");
  }
  if (st.has_following()) {
    const auto& f = st.following();
    absl::StrAppend(&out, "following ",
                    absl::StripPrefix(v1::LockState_Name(f.lock_state()), "LOCK_STATE_"));
    if (f.track_id() != 0) absl::StrAppend(&out, " track ", f.track_id());
    absl::StrAppend(
        &out, f.following_enabled() ? ", on" : ", off", f.emergency_stop() ? ", E-STOP" : "",
        absl::StrFormat(
            " | v %.2f m/s w %.2f rad/s (%s)\n", f.linear_mps(), f.angular_radps(),
            absl::StripPrefix(v1::LimitReason_Name(f.limit_reason()), "LIMIT_REASON_")));
  }
  if (st.has_recording() && st.recording().state() != v1::RECORDING_STATE_IDLE) {
    const auto& r = st.recording();
    absl::StrAppend(
        &out,
        absl::StrFormat("recording %s %s: %d messages, %d bytes on disk, %d dropped%s\n",
                        absl::StripPrefix(v1::RecordingState_Name(r.state()), "RECORDING_STATE_"),
                        r.current_file(), r.messages_total(), r.bytes_on_disk(),
                        r.frames_dropped_total(), r.error().empty() ? "" : " (" + r.error() + ")"));
  }
  if (st.streams_size() > 0) {
    absl::StrAppend(&out, "streams:\n");
    for (const auto& s : st.streams()) {
      absl::StrAppend(
          &out, absl::StrFormat("  %-24s %3d subscribers, %d published, %d sent, %d dropped\n",
                                s.rpc(), s.subscribers(), s.frames_published_total(),
                                s.frames_sent_total(), s.frames_dropped_total()));
    }
  }
  return out;
}

std::string FormatStatusJson(const v1::GetStatusResponse& st) {
  // One line, as every `legctl --json` answer is.
  return ProtoJson(st);
}

}  // namespace legd::client
