#pragma once

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "base/clock.h"
#include "base/metrics.h"
#include "drivers/r2000/r2000_driver.h"
#include "drivers/source/lidar_reporter.h"
#include "drivers/source/source_registry.h"

namespace legd::r2000 {

// The live R2000 (r2000://HOST[:PORT]?...) as a scan source: the driver's
// scans become frames stamped with their arrival on the monotonic clock and
// the scan period configured on the sensor, its phase becomes the "source"
// component's state, and its counters become legd_lidar_* metrics.
class R2000Source final : public source::ScanSourceInterface {
 public:
  // Fills in what the sensor cannot know (the simulation's ground truth and
  // pose) before a frame goes on; may be null.
  using Annotator = std::function<void(ScanFrame* frame)>;

  // `label` names the source in its state detail (default r2000://HOST:PORT).
  R2000Source(R2000Options options, source::SourceContext context, Annotator annotate = nullptr,
              std::string label = "");
  ~R2000Source() override { Stop(); }

  void Start() override { driver_.Start(); }
  void Stop() override { driver_.Stop(); }

 private:
  using State = R2000Driver::State;
  void OnScan(LaserScan scan, MonoTime arrival, double decode_s);

  const absl::Duration scan_period_;
  const FrameCallback on_frame_;
  const Annotator annotate_;
  source::LidarReporter<State> reporter_;
  metrics::Histogram* decode_latency_;
  size_t frames_ = 0;   // driver thread only
  R2000Driver driver_;  // last: its thread uses the members above
};

// r2000://HOST[:PORT][?...] (R2000ConfigFromUri, R2000OptionsFrom) and
// capture://FILE[?loop=true&rate=1.0] (CaptureReplaySource).
absl::Status RegisterR2000Sources(source::SourceRegistry* registry);

}  // namespace legd::r2000
