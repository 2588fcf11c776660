#include "drivers/r2000/r2000_source.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/status_macros.h"
#include "drivers/r2000/capture_replay_source.h"
#include "drivers/r2000/http_client.h"
#include "drivers/source/live_frame.h"

namespace legd::r2000 {
namespace {

using State = R2000Driver::State;

const std::vector<source::LidarReporter<State>::CounterSpec> kCounters = {
    {"legd_lidar_packets_total", "Scan data packets received",
     [](const State& s) { return s.stream.packets; }},
    {"legd_lidar_lost_packets_total", "Scan data packets that never arrived",
     [](const State& s) { return s.stream.lost_packets; }},
    {"legd_lidar_invalid_packets_total", "Framed packets that failed to parse",
     [](const State& s) { return s.stream.invalid_packets; }},
    {"legd_lidar_mismatched_packets_total",
     "Packets dropped for a scan frequency, points per scan or angular increment other than legd "
     "set",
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
  std::string d = absl::StrCat(s.stream.lost_packets, " lost packets, ",
                               s.stream.mismatched_packets, " mismatched packets");
  if (!s.last_mismatch.empty()) absl::StrAppend(&d, " (latest: ", s.last_mismatch, ")");
  absl::StrAppend(&d, ", ", s.stream.flagged_scans, " flagged scans");
  if (!s.last_flagged.empty()) absl::StrAppend(&d, " (latest: ", s.last_flagged, ")");
  absl::StrAppend(&d, ", ", s.foreign_datagrams, " foreign datagrams");
  if (!s.warnings.empty()) absl::StrAppend(&d, ", device warnings: ", s.warnings);
  return d;
}

}  // namespace

R2000Source::R2000Source(R2000Options options, source::SourceContext context, Annotator annotate,
                         std::string label)
    : scan_period_(absl::Seconds(1.0 / options.scan_frequency_hz)),
      on_frame_(std::move(context.on_frame)),
      annotate_(std::move(annotate)),
      reporter_(context.metrics,
                label.empty() ? absl::StrCat("r2000://", options.host, ":", options.http_port)
                              : std::move(label),
                kCounters, std::move(context.on_state), source::SensorLabels(context)),
      decode_latency_(context.metrics
                          ->NewHistogramFamily("legd_stage_latency_seconds",
                                               "Wall-clock time of each per-scan stage",
                                               metrics::kStageLatencyBuckets)
                          ->Add({{"stage", "decode"}})),
      driver_(
          std::move(options), context.clock, std::make_unique<CurlHttpClient>(),
          [this](LaserScan scan, MonoTime arrival, double decode_s) {
            OnScan(std::move(scan), arrival, decode_s);
          },
          [this](const State& s) { reporter_.Report(s, ChecksDetail(s)); }) {}

void R2000Source::OnScan(LaserScan scan, MonoTime arrival, double decode_s) {
  decode_latency_->Observe(decode_s);
  ScanFrame f = source::LiveFrame(std::move(scan), arrival, scan_period_);
  if (annotate_) annotate_(&f);
  on_frame_(f, frames_++);
}

absl::Status RegisterR2000Sources(source::SourceRegistry* registry) {
  if (auto s = registry->Register(source::TypedSourceKind<v1::R2000SourceConfig>(
          "r2000", "r2000://HOST[:PORT][?...]", v1::SourceConfig::kR2000,
          &v1::SourceConfig::mutable_r2000, &v1::SourceConfig::r2000, R2000ConfigFromUri,
          [](const v1::R2000SourceConfig& config, source::SourceContext context)
              -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
            ASSIGN_OR_RETURN(auto options, R2000OptionsFrom(config));
            // A device that is not there yet is not a start-up error: the
            // source keeps trying (DEGRADED) until it answers.
            return std::make_unique<R2000Source>(std::move(options), std::move(context));
          }));
      !s.ok()) {
    return s;
  }
  return registry->Register(source::TypedSourceKind<v1::CaptureSourceConfig>(
      "capture", "capture://FILE[?loop=true&rate=1.0]", v1::SourceConfig::kCapture,
      &v1::SourceConfig::mutable_capture, &v1::SourceConfig::capture,
      CaptureReplaySource::ConfigFromUri, CaptureReplaySource::Create));
}

}  // namespace legd::r2000
