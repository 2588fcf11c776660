#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "drivers/r2000/r2000_driver.h"
#include "server/app/replay_source.h"
#include "base/clock.h"
#include "server/metrics/metrics.h"

namespace legd {

// The live R2000 (r2000://HOST[:PORT]?...) as a scan source: the driver's
// scans become frames stamped with their arrival on the monotonic clock and
// the scan period configured on the sensor, its phase becomes the "source"
// component's state (streaming → RUNNING, reconnecting → DEGRADED with the
// last error), and its counters become legd_lidar_* metrics.
class R2000Source final : public ScanSourceInterface {
 public:
  // Fills in what the sensor cannot know (the simulation's ground truth and
  // pose) before a frame goes on; may be null.
  using Annotator = std::function<void(ScanFrame* frame)>;

  // `label` names the source in its state detail (default r2000://HOST:PORT).
  // `clock` must outlive the source.
  R2000Source(r2000::R2000Options options, const Clock* clock, metrics::Registry* metrics,
              FrameCallback on_frame, StateCallback on_state, Annotator annotate = nullptr,
              std::string label = "");
  ~R2000Source() override { Stop(); }

  void Start() override { driver_.Start(); }
  void Stop() override { driver_.Stop(); }

 private:
  using State = r2000::R2000Driver::State;
  void OnScan(LaserScan scan, MonoTime arrival, double decode_s);
  void OnState(const State& s);
  void ExportCounters(const State& s);

  const std::string uri_;
  const absl::Duration scan_period_;
  const FrameCallback on_frame_;
  const Annotator annotate_;
  const StateCallback on_state_;
  metrics::Gauge* connected_;
  metrics::Gauge* scan_rate_;
  // Each legd_lidar_*_total counter with the state field it follows.
  std::vector<std::pair<metrics::Counter*, uint64_t (*)(const State&)>> counters_;
  metrics::Counter* reconnects_;
  metrics::Histogram* decode_latency_;
  State reported_;      // counters already exported (driver thread only)
  size_t frames_ = 0;   // driver thread only
  r2000::R2000Driver driver_;  // last: its thread uses the members above
};

}  // namespace legd
