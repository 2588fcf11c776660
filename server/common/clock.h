#pragma once

#include "absl/time/time.h"

namespace legd {

// Anything that needs "now" takes a Clock, so tests drive time by hand.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual absl::Time Now() const = 0;
};

// Wall-clock time (absl::Now()).
class RealClock final : public Clock {
 public:
  absl::Time Now() const override { return absl::Now(); }
};

}  // namespace legd
