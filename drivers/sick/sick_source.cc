#include "drivers/sick/sick_source.h"

#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/source/live_frame.h"

namespace legd::sick {
namespace {

using State = SickDriver::State;

const std::vector<source::LidarReporter<State>::CounterSpec> kCounters = {
    {"legd_lidar_telegrams_total", "CoLa telegrams framed from the LiDAR",
     [](const State& s) { return s.stream.telegrams; }},
    {"legd_lidar_invalid_telegrams_total", "Framed telegrams that failed to decode",
     [](const State& s) { return s.stream.invalid_telegrams; }},
    {"legd_lidar_flagged_scans_total", "Scans dropped because the device reported an error",
     [](const State& s) { return s.stream.error_scans; }},
    {"legd_lidar_warned_scans_total", "Scans published while the device flagged a warning",
     [](const State& s) { return s.stream.warning_scans; }},
    {"legd_lidar_lost_scans_total", "Scans missing by the telegram counter",
     [](const State& s) { return s.stream.lost_scans; }},
    {"legd_lidar_bad_checksums_total", "CoLa-B telegrams with a wrong checksum",
     [](const State& s) { return s.stream.bad_checksums; }},
    {"legd_lidar_resyncs_total", "Times the stream was searched for a telegram start",
     [](const State& s) { return s.stream.resyncs; }},
};

std::string ChecksDetail(const State& s) {
  std::string d = absl::StrCat(s.stream.lost_scans, " lost scans, ", s.stream.error_scans,
                               " error scans, ", s.stream.invalid_telegrams, " invalid telegrams, ",
                               s.stream.bad_checksums, " bad checksums");
  if (!s.device_status.empty()) absl::StrAppend(&d, ", device status ", s.device_status);
  return d;
}

}  // namespace

SickSource::SickSource(SickOptions options, source::SourceContext context)
    : on_frame_(std::move(context.on_frame)),
      on_state_(context.on_state),
      reporter_(context.metrics, absl::StrCat("sick://", options.host, ":", EffectivePort(options)),
                kCounters, std::move(context.on_state), source::SensorLabels(context)),
      driver_(
          std::move(options), context.clock,
          [this](LaserScan scan, MonoTime arrival) {
            on_frame_(source::LiveFrame(std::move(scan), arrival, absl::ZeroDuration()), frames_++);
          },
          [this](const State& s) { reporter_.Report(s, ChecksDetail(s)); }) {}

void SickSource::Start() {
  // Options from SickOptionsFrom passed the driver's check already.
  if (absl::Status s = driver_.Start(); !s.ok())
    on_state_(v1::COMPONENT_STATE_FAILED, std::string(s.message()));
}

absl::Status RegisterSickSource(source::SourceRegistry* registry) {
  return registry->Register(source::TypedSourceKind<v1::SickSourceConfig>(
      "sick", "sick://HOST[:PORT][?...]", v1::SourceConfig::kSick, &v1::SourceConfig::mutable_sick,
      &v1::SourceConfig::sick, SickConfigFromUri,
      [](const v1::SickSourceConfig& config, source::SourceContext context)
          -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
        ASSIGN_OR_RETURN(auto options, SickOptionsFrom(config));
        return std::make_unique<SickSource>(std::move(options), std::move(context));
      }));
}

}  // namespace legd::sick
