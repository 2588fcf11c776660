#pragma once

#include <memory>

#include "drivers/r2000/r2000_driver.h"
#include "server/app/replay_source.h"
#include "server/metrics/metrics.h"

namespace legd {

// The live R2000 (r2000://HOST[:PORT]?...) as a scan source: the driver's
// scans become frames, its phase becomes the "source" component's state
// (streaming → RUNNING, reconnecting → DEGRADED with the last error), and
// its counters become legd_lidar_* metrics.
class R2000Source final : public ScanSourceInterface {
 public:
  // Fills in what the sensor cannot know (the simulation's ground truth and
  // pose) before a frame goes on; may be null.
  using Annotator = std::function<void(drivers::AnnotatedFrame* frame)>;

  // `label` names the source in its state detail (default r2000://HOST:PORT).
  R2000Source(r2000::R2000Options options, metrics::Registry* metrics, FrameCallback on_frame,
              StateCallback on_state, Annotator annotate = nullptr, std::string label = "");
  ~R2000Source() override { Stop(); }

  void Start() override { driver_.Start(); }
  void Stop() override { driver_.Stop(); }

 private:
  void OnState(const r2000::R2000Driver::State& s);

  const std::string uri_;
  const FrameCallback on_frame_;
  const Annotator annotate_;
  const StateCallback on_state_;
  metrics::Gauge* connected_;
  metrics::Gauge* scan_rate_;
  metrics::Counter* packets_;
  metrics::Counter* lost_packets_;
  metrics::Counter* invalid_packets_;
  metrics::Counter* resyncs_;
  metrics::Counter* reconnects_;
  metrics::Histogram* decode_latency_;
  r2000::R2000Driver::State reported_;  // counters already exported (driver thread only)
  size_t frames_ = 0;                   // driver thread only
  r2000::R2000Driver driver_;           // last: its thread uses the members above
};

}  // namespace legd
