#pragma once

#include <string>

#include "absl/status/status.h"
#include "drivers/sick/sick_driver.h"
#include "drivers/source/lidar_reporter.h"
#include "drivers/source/source_registry.h"

namespace legd::sick {

// A SICK TiM/LMS over CoLa (sick://HOST[:PORT]?...) as a scan source: the
// driver's scans become frames stamped with their arrival on the monotonic
// clock, its phase the "source" component's state, its counters
// legd_lidar_* metrics. The scan period is measured from arrivals.
class SickSource final : public source::ScanSourceInterface {
 public:
  // `options` must pass ValidateSickOptions (SickOptionsFrom checks).
  SickSource(SickOptions options, source::SourceContext context);
  ~SickSource() override { Stop(); }

  void Start() override;
  void Stop() override { driver_.Stop(); }

 private:
  using State = SickDriver::State;

  const FrameCallback on_frame_;
  const StateCallback on_state_;
  source::LidarReporter<State> reporter_;
  size_t frames_ = 0;  // driver thread only
  SickDriver driver_;  // last: its thread uses the members above
};

// sick://HOST[:PORT][?...] (SickConfigFromUri, SickOptionsFrom).
absl::Status RegisterSickSource(source::SourceRegistry* registry);

}  // namespace legd::sick
