#include "server/app/r2000_source.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace legd {

R2000Source::R2000Source(r2000::R2000Options options, metrics::Registry* metrics,
                         FrameCallback on_frame, StateCallback on_state, Annotator annotate,
                         std::string label)
    : uri_(label.empty() ? absl::StrCat("r2000://", options.host, ":", options.http_port) : std::move(label)),
      on_frame_(std::move(on_frame)),
      annotate_(std::move(annotate)),
      on_state_(std::move(on_state)),
      connected_(metrics->NewGaugeFamily("legd_lidar_connected",
                                         "1 while the LiDAR streams scans, 0 otherwise")->Add({})),
      scan_rate_(metrics->NewGaugeFamily("legd_lidar_scan_rate_hertz",
                                         "Complete scans per second from the LiDAR")->Add({})),
      packets_(metrics->NewCounterFamily("legd_lidar_packets_total", "Scan data packets received")->Add({})),
      lost_packets_(metrics->NewCounterFamily("legd_lidar_lost_packets_total",
                                              "Scan data packets that never arrived")->Add({})),
      invalid_packets_(metrics->NewCounterFamily("legd_lidar_invalid_packets_total",
                                                 "Framed packets that failed to parse")->Add({})),
      resyncs_(metrics->NewCounterFamily("legd_lidar_resyncs_total",
                                         "Times the TCP stream was searched for the packet magic")->Add({})),
      reconnects_(metrics->NewCounterFamily("legd_lidar_reconnects_total",
                                            "Sessions with the LiDAR after the first")->Add({})),
      decode_latency_(metrics->NewHistogramFamily("legd_stage_latency_seconds",
                                                  "Wall-clock time of each per-scan stage",
                                                  metrics::kStageLatencyBuckets)
                          ->Add({{"stage", "decode"}})),
      driver_(
          std::move(options), std::make_unique<r2000::CurlHttpClient>(),
          [this](perception::LaserScan scan, double decode_s) {
            decode_latency_->Observe(decode_s);
            drivers::AnnotatedFrame f;
            f.bag_time = scan.acquisition_time;
            f.completed_time = scan.acquisition_time +
                               absl::Seconds(scan.beam_time_offset_s.empty() ? 0.0 : scan.beam_time_offset_s.back());
            f.scan = std::move(scan);
            if (annotate_) annotate_(&f);
            on_frame_(f, frames_++);
          },
          [this](const r2000::R2000Driver::State& s) { OnState(s); }) {}

void R2000Source::OnState(const r2000::R2000Driver::State& s) {
  using Phase = r2000::R2000Driver::Phase;
  connected_->Set(s.phase == Phase::kStreaming ? 1 : 0);
  scan_rate_->Set(s.scan_rate_hz);
  packets_->Increment(static_cast<double>(s.packets - reported_.packets));
  lost_packets_->Increment(static_cast<double>(s.lost_packets - reported_.lost_packets));
  invalid_packets_->Increment(static_cast<double>(s.invalid_packets - reported_.invalid_packets));
  resyncs_->Increment(static_cast<double>(s.resyncs - reported_.resyncs));
  if (s.sessions > 1 && s.sessions > reported_.sessions) {
    reconnects_->Increment(static_cast<double>(s.sessions - std::max<uint64_t>(reported_.sessions, 1)));
  }
  reported_ = s;
  switch (s.phase) {
    case Phase::kStarting:
      on_state_(v1::COMPONENT_STATE_STARTING, absl::StrCat("connecting to ", uri_));
      break;
    case Phase::kStreaming:
      on_state_(v1::COMPONENT_STATE_RUNNING,
                absl::StrFormat("%s: %s at %.1f Hz, %d scans, %d lost packets, %d reconnects", uri_,
                                s.device, s.scan_rate_hz, s.scans, s.lost_packets,
                                s.sessions > 0 ? s.sessions - 1 : 0));
      break;
    case Phase::kReconnecting:
      on_state_(v1::COMPONENT_STATE_DEGRADED,
                absl::StrCat(uri_, ": reconnecting after: ", s.last_error));
      break;
    case Phase::kStopped:
      on_state_(v1::COMPONENT_STATE_STOPPED, absl::StrCat(uri_, ": stopped"));
      break;
  }
}

}  // namespace legd
