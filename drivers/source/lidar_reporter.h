#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/metrics.h"
#include "drivers/source/scan_source.h"

namespace legd::source {

// What every live LiDAR source does with its driver's state: the
// legd_lidar_* metrics, and the driver's phase as the "source" component's
// state (streaming → RUNNING, reconnecting → DEGRADED with the last error).
// `State` is a driver's state: phase (with kStarting, kStreaming,
// kReconnecting, kStopped), device, scan_rate_hz, scans, sessions,
// last_error. Called on the driver's thread only.
template <typename State>
class LidarReporter {
 public:
  // One legd_lidar_*_total counter that follows a monotonic field of State.
  struct CounterSpec {
    const char* name;
    const char* help;
    uint64_t (*value)(const State&);
  };

  // `uri` names the source in its state detail; `labels` its metrics (the
  // sensor's name on a robot with several).
  LidarReporter(metrics::Registry* metrics, std::string uri,
                const std::vector<CounterSpec>& counters,
                ScanSourceInterface::StateCallback on_state, const metrics::Labels& labels = {})
      : uri_(std::move(uri)),
        on_state_(std::move(on_state)),
        connected_(metrics
                       ->NewGaugeFamily("legd_lidar_connected",
                                        "1 while the LiDAR streams scans, 0 otherwise")
                       ->Add(labels)),
        scan_rate_(metrics
                       ->NewGaugeFamily("legd_lidar_scan_rate_hertz",
                                        "Complete scans per second from the LiDAR")
                       ->Add(labels)),
        reconnects_(metrics
                        ->NewCounterFamily("legd_lidar_reconnects_total",
                                           "Sessions with the LiDAR after the first")
                        ->Add(labels)) {
    for (const CounterSpec& c : counters) {
      counters_.emplace_back(metrics->NewCounterFamily(c.name, c.help)->Add(labels), c.value);
    }
  }

  const std::string& uri() const { return uri_; }

  // Exports `s` and reports its phase; `checks` (the driver's own counts
  // and latest problems) goes in the RUNNING and DEGRADED details.
  void Report(const State& s, const std::string& checks) {
    using Phase = decltype(s.phase);
    connected_->Set(s.phase == Phase::kStreaming ? 1 : 0);
    scan_rate_->Set(s.scan_rate_hz);
    Export(s);
    switch (s.phase) {
      case Phase::kStarting:
        on_state_(v1::COMPONENT_STATE_STARTING, absl::StrCat("connecting to ", uri_));
        break;
      case Phase::kStreaming:
        on_state_(
            v1::COMPONENT_STATE_RUNNING,
            absl::StrFormat("%s: %s at %.1f Hz, %d scans, %d reconnects, %s", uri_, s.device,
                            s.scan_rate_hz, s.scans, s.sessions > 0 ? s.sessions - 1 : 0, checks));
        break;
      case Phase::kReconnecting:
        on_state_(v1::COMPONENT_STATE_DEGRADED,
                  absl::StrCat(uri_, ": reconnecting after: ", s.last_error, "; ", checks));
        break;
      case Phase::kStopped:
        on_state_(v1::COMPONENT_STATE_STOPPED, absl::StrCat(uri_, ": stopped"));
        break;
    }
  }

 private:
  void Export(const State& s) {
    for (const auto& [counter, value] : counters_) {
      counter->Increment(static_cast<double>(value(s) - value(reported_)));
    }
    if (s.sessions > 1 && s.sessions > reported_.sessions) {
      reconnects_->Increment(
          static_cast<double>(s.sessions - std::max<uint64_t>(reported_.sessions, 1)));
    }
    reported_ = s;
  }

  const std::string uri_;
  const ScanSourceInterface::StateCallback on_state_;
  metrics::Gauge* const connected_;
  metrics::Gauge* const scan_rate_;
  metrics::Counter* const reconnects_;
  std::vector<std::pair<metrics::Counter*, uint64_t (*)(const State&)>> counters_;
  State reported_;  // counters already exported
};

}  // namespace legd::source
