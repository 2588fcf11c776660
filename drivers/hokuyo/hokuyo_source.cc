#include "drivers/hokuyo/hokuyo_source.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/source/live_frame.h"

namespace legd::hokuyo {
namespace {

using State = HokuyoDriver::State;

// 5 to 100 Hz: wider than any SCIP sensor's rate.
constexpr absl::Duration kShortestScanPeriod = absl::Milliseconds(10);
constexpr absl::Duration kLongestScanPeriod = absl::Milliseconds(200);

const std::vector<source::LidarReporter<State>::CounterSpec> kCounters = {
    {"legd_lidar_replies_total", "SCIP reply blocks framed from the LiDAR",
     [](const State& s) { return s.stream.replies; }},
    {"legd_lidar_bad_replies_total",
     "Scan replies refused: a bad checksum, a cut block or a wrong length",
     [](const State& s) { return s.stream.bad_replies; }},
    {"legd_lidar_flagged_scans_total", "Scan replies with an error status from the device",
     [](const State& s) { return s.stream.error_status; }},
    {"legd_lidar_unstable_scans_total",
     "Scan replies skipped while the device reported unstable rotation (0M)",
     [](const State& s) { return s.stream.unstable; }},
    {"legd_lidar_lost_scans_total", "Scans missing by the sensor's timestamps",
     [](const State& s) { return s.stream.timestamp_gaps; }},
    {"legd_lidar_clock_resets_total", "Times the sensor's clock went back (a reset or reboot)",
     [](const State& s) { return s.stream.clock_resets; }},
    {"legd_lidar_resyncs_total", "Times garbage was cut out of the stream",
     [](const State& s) { return s.stream.resyncs; }},
};

std::string ChecksDetail(const State& s) {
  std::string d =
      absl::StrCat(s.stream.timestamp_gaps, " lost scans, ", s.stream.bad_replies, " bad replies, ",
                   s.stream.error_status, " error replies, ", s.stream.unstable, " unstable");
  if (!s.last_reply_error.empty()) absl::StrAppend(&d, " (latest: ", s.last_reply_error, ")");
  if (!s.sensor_status.empty()) absl::StrAppend(&d, ", sensor: ", s.sensor_status);
  return d;
}

}  // namespace

HokuyoSource::HokuyoSource(std::string uri, source::SourceContext context)
    : on_frame_(std::move(context.on_frame)),
      reporter_(context.metrics, std::move(uri), kCounters, std::move(context.on_state),
                source::SensorLabels(context)) {}

absl::StatusOr<std::unique_ptr<HokuyoSource>> HokuyoSource::Create(HokuyoOptions options,
                                                                   source::SourceContext context) {
  const Clock* clock = context.clock;
  std::unique_ptr<HokuyoSource> s(new HokuyoSource(
      absl::StrCat("hokuyo://", options.host, ":", options.port), std::move(context)));
  HokuyoSource* self = s.get();
  ASSIGN_OR_RETURN(
      s->driver_,
      HokuyoDriver::Create(
          std::move(options), clock,
          [self](LaserScan scan, MonoTime arrival) {
            const absl::Duration period = absl::Nanoseconds(self->scan_period_ns_.load());
            self->on_frame_(source::LiveFrame(std::move(scan), arrival, period), self->frames_++);
          },
          [self](const State& state) { self->OnState(state); }));
  return s;
}

void HokuyoSource::OnState(const State& s) {
  // Until PP is read the period is measured from arrivals.
  if (!s.parameters.model.empty())
    scan_period_ns_.store(absl::ToInt64Nanoseconds(ScanPeriodForMotion(s.parameters)));
  reporter_.Report(s, ChecksDetail(s));
}

absl::Duration ScanPeriodForMotion(const SensorParameters& pp) {
  if (pp.scan_rpm <= 0) return absl::ZeroDuration();
  const absl::Duration period = absl::Seconds(pp.scan_period_s());
  return period >= kShortestScanPeriod && period <= kLongestScanPeriod ? period
                                                                       : absl::ZeroDuration();
}

absl::Status RegisterHokuyoSource(source::SourceRegistry* registry) {
  return registry->Register(source::TypedSourceKind<v1::HokuyoSourceConfig>(
      "hokuyo", "hokuyo://HOST[:PORT][?...]", v1::SourceConfig::kHokuyo,
      &v1::SourceConfig::mutable_hokuyo, &v1::SourceConfig::hokuyo, HokuyoConfigFromUri,
      [](const v1::HokuyoSourceConfig& config, source::SourceContext context)
          -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
        ASSIGN_OR_RETURN(auto options, HokuyoOptionsFrom(config));
        ASSIGN_OR_RETURN(auto source, HokuyoSource::Create(std::move(options), std::move(context)));
        return std::unique_ptr<source::ScanSourceInterface>(std::move(source));
      }));
}

}  // namespace legd::hokuyo
