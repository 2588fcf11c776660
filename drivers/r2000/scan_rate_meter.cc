#include "drivers/r2000/scan_rate_meter.h"

namespace legd::r2000 {

void ScanRateMeter::Add(MonoTime arrival) {
  arrivals_.push_back(arrival);
  while (arrivals_.size() > 2 && arrival - arrivals_.front() > window_) arrivals_.pop_front();
  const absl::Duration span = arrivals_.back() - arrivals_.front();
  if (span > absl::ZeroDuration()) {
    hz_ = static_cast<double>(arrivals_.size() - 1) / absl::ToDoubleSeconds(span);
  }
}

void ScanRateMeter::Clear() {
  arrivals_.clear();
  hz_ = 0;
}

}  // namespace legd::r2000
