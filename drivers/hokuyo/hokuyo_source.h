#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "drivers/hokuyo/hokuyo_driver.h"
#include "drivers/source/lidar_reporter.h"
#include "drivers/source/source_registry.h"

namespace legd::hokuyo {

// A Hokuyo over SCIP 2.0 (hokuyo://HOST[:PORT]?...) as a scan source: the
// driver's scans become frames stamped with their arrival on the monotonic
// clock and the scan period the sensor reports (PP SCAN), its phase the
// "source" component's state, its counters legd_lidar_* metrics.
class HokuyoSource final : public source::ScanSourceInterface {
 public:
  // INVALID_ARGUMENT for options out of range.
  static absl::StatusOr<std::unique_ptr<HokuyoSource>> Create(HokuyoOptions options,
                                                              source::SourceContext context);
  ~HokuyoSource() override { Stop(); }

  void Start() override { driver_->Start(); }
  void Stop() override {
    if (driver_ != nullptr) driver_->Stop();
  }

 private:
  using State = HokuyoDriver::State;
  HokuyoSource(std::string uri, source::SourceContext context);
  void OnState(const State& s);

  const FrameCallback on_frame_;
  source::LidarReporter<State> reporter_;
  // From the sensor's PP, once a session has read it; zero before.
  std::atomic<int64_t> scan_period_ns_{0};
  size_t frames_ = 0;                     // driver thread only
  std::unique_ptr<HokuyoDriver> driver_;  // last: its thread uses the members above
};

// The scan period the frames carry for the motion rule's age limit: the one
// the sensor reports (PP SCAN) when plausible (5 to 100 Hz; SCIP sensors
// run at 10 to 40 Hz), else zero - measured from arrivals - so a sensor's
// word cannot stretch how long stale data may drive the wheels.
absl::Duration ScanPeriodForMotion(const SensorParameters& pp);

// hokuyo://HOST[:PORT][?...] (HokuyoConfigFromUri, HokuyoOptionsFrom).
absl::Status RegisterHokuyoSource(source::SourceRegistry* registry);

}  // namespace legd::hokuyo
