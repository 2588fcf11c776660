#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/metrics.h"

namespace legd::metrics {

// A state exported one series per state (OpenMetrics' StateSet): the
// current state's series is 1, the others 0, so a query or an alert names
// the state (`{state="failed"} == 1`) and needs no table of numbers. The
// series are resolved once, here, so setting the state - on the scan
// thread, every scan - is a few stores, no label lookups. Not thread-safe:
// callers that set one set from several threads serialise their calls.
class StateSet {
 public:
  // `labels`: the other labels of this set's series.
  StateSet(Family<Gauge>* family, Labels labels, const std::vector<std::string>& states) {
    for (const std::string& state : states) {
      labels["state"] = state;
      gauges_.emplace_back(state, family->Add(labels));
    }
  }

  // `current` at 1, the others at 0 (all at 0 for a name not among them).
  void Set(const std::string& current) {
    for (auto& [state, gauge] : gauges_) gauge->Set(state == current ? 1.0 : 0.0);
  }

 private:
  std::vector<std::pair<std::string, Gauge*>> gauges_;
};

}  // namespace legd::metrics
