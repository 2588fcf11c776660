#include "server/app/r2000_source.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace legd {
namespace {

using State = r2000::R2000Driver::State;

struct CounterSpec {
  const char* name;
  const char* help;
  uint64_t (*value)(const State&);
};

const CounterSpec kCounters[] = {
    {"legd_lidar_packets_total", "Scan data packets received",
     [](const State& s) { return s.stream.packets; }},
    {"legd_lidar_lost_packets_total", "Scan data packets that never arrived",
     [](const State& s) { return s.stream.lost_packets; }},
    {"legd_lidar_invalid_packets_total", "Framed packets that failed to parse",
     [](const State& s) { return s.stream.invalid_packets; }},
    {"legd_lidar_mismatched_packets_total",
     "Packets dropped for a scan frequency, points per scan or angular increment other than legd set",
     [](const State& s) { return s.stream.mismatched_packets; }},
    {"legd_lidar_flagged_scans_total",
     "Scans dropped because a packet's status flags marked the data unusable",
     [](const State& s) { return s.stream.flagged_scans; }},
    {"legd_lidar_warned_scans_total", "Scans published while the device flagged a warning",
     [](const State& s) { return s.stream.warned_scans; }},
    {"legd_lidar_foreign_datagrams_total",
     "UDP datagrams from another address than the sensor's, ignored",
     [](const State& s) { return s.foreign_datagrams; }},
    {"legd_lidar_resyncs_total", "Times the TCP stream was searched for the packet magic",
     [](const State& s) { return s.stream.resyncs; }},
};

// The checks' counts, and why the latest packet or scan was dropped.
std::string ChecksDetail(const State& s) {
  std::string d = absl::StrCat(s.stream.mismatched_packets, " mismatched packets");
  if (!s.last_mismatch.empty()) absl::StrAppend(&d, " (latest: ", s.last_mismatch, ")");
  absl::StrAppend(&d, ", ", s.stream.flagged_scans, " flagged scans");
  if (!s.last_flagged.empty()) absl::StrAppend(&d, " (latest: ", s.last_flagged, ")");
  absl::StrAppend(&d, ", ", s.foreign_datagrams, " foreign datagrams");
  if (!s.warnings.empty()) absl::StrAppend(&d, ", device warnings: ", s.warnings);
  return d;
}

}  // namespace

R2000Source::R2000Source(r2000::R2000Options options, const Clock* clock, metrics::Registry* metrics,
                         FrameCallback on_frame, StateCallback on_state, Annotator annotate,
                         std::string label)
    : uri_(label.empty() ? absl::StrCat("r2000://", options.host, ":", options.http_port) : std::move(label)),
      scan_period_(absl::Seconds(1.0 / options.scan_frequency_hz)),
      on_frame_(std::move(on_frame)),
      annotate_(std::move(annotate)),
      on_state_(std::move(on_state)),
      connected_(metrics->NewGaugeFamily("legd_lidar_connected",
                                         "1 while the LiDAR streams scans, 0 otherwise")->Add({})),
      scan_rate_(metrics->NewGaugeFamily("legd_lidar_scan_rate_hertz",
                                         "Complete scans per second from the LiDAR")->Add({})),
      reconnects_(metrics->NewCounterFamily("legd_lidar_reconnects_total",
                                            "Sessions with the LiDAR after the first")->Add({})),
      decode_latency_(metrics->NewHistogramFamily("legd_stage_latency_seconds",
                                                  "Wall-clock time of each per-scan stage",
                                                  metrics::kStageLatencyBuckets)
                          ->Add({{"stage", "decode"}})),
      driver_(
          std::move(options), clock, std::make_unique<r2000::CurlHttpClient>(),
          [this](LaserScan scan, MonoTime arrival, double decode_s) {
            OnScan(std::move(scan), arrival, decode_s);
          },
          [this](const State& s) { OnState(s); }) {
  for (const CounterSpec& c : kCounters) {
    counters_.emplace_back(metrics->NewCounterFamily(c.name, c.help)->Add({}), c.value);
  }
}

void R2000Source::OnScan(LaserScan scan, MonoTime arrival, double decode_s) {
  decode_latency_->Observe(decode_s);
  ScanFrame f;
  f.bag_time = scan.acquisition_time;
  f.completed_time = scan.acquisition_time +
                     absl::Seconds(scan.beam_time_offset_s.empty() ? 0.0 : scan.beam_time_offset_s.back());
  f.arrival = arrival;
  f.nominal_scan_period = scan_period_;
  f.scan = std::move(scan);
  if (annotate_) annotate_(&f);
  on_frame_(f, frames_++);
}

void R2000Source::ExportCounters(const State& s) {
  for (const auto& [counter, value] : counters_) {
    counter->Increment(static_cast<double>(value(s) - value(reported_)));
  }
  if (s.sessions > 1 && s.sessions > reported_.sessions) {
    reconnects_->Increment(static_cast<double>(s.sessions - std::max<uint64_t>(reported_.sessions, 1)));
  }
  reported_ = s;
}

void R2000Source::OnState(const State& s) {
  using Phase = r2000::R2000Driver::Phase;
  connected_->Set(s.phase == Phase::kStreaming ? 1 : 0);
  scan_rate_->Set(s.scan_rate_hz);
  ExportCounters(s);
  switch (s.phase) {
    case Phase::kStarting:
      on_state_(v1::COMPONENT_STATE_STARTING, absl::StrCat("connecting to ", uri_));
      break;
    case Phase::kStreaming:
      on_state_(v1::COMPONENT_STATE_RUNNING,
                absl::StrFormat("%s: %s at %.1f Hz, %d scans, %d lost packets, %d reconnects, %s", uri_,
                                s.device, s.scan_rate_hz, s.scans, s.stream.lost_packets,
                                s.sessions > 0 ? s.sessions - 1 : 0, ChecksDetail(s)));
      break;
    case Phase::kReconnecting:
      on_state_(v1::COMPONENT_STATE_DEGRADED,
                absl::StrCat(uri_, ": reconnecting after: ", s.last_error, "; ", ChecksDetail(s)));
      break;
    case Phase::kStopped:
      on_state_(v1::COMPONENT_STATE_STOPPED, absl::StrCat(uri_, ": stopped"));
      break;
  }
}

}  // namespace legd
