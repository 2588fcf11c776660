#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "gtest/gtest.h"

namespace legd::testing {

// A scan callback that sleeps `pause` at every `every`-th call: the
// pipeline now and then taking longer than a scan period, so that the next
// scan's bytes wait in the socket.
inline std::function<void()> SlowEvery(int every, absl::Duration pause) {
  auto calls = std::make_shared<int>(0);
  return [calls, every, pause] {
    if (++*calls % every == 0) absl::SleepFor(pause);
  };
}

// Each scan after a slow call (SlowEvery) came while that call ran, so it
// must be dated before the call returned, not when the reader got round to
// it. `arrivals[i]` is scan i's date, `returned_at[i]` when its callback
// returned.
inline void ExpectDatedBeforeTheSlowCallsReturned(const std::vector<MonoTime>& arrivals,
                                                  const std::vector<MonoTime>& returned_at,
                                                  int every) {
  int checked = 0;
  for (size_t k = every - 1; k + 1 < arrivals.size() && k < returned_at.size(); k += every) {
    EXPECT_LT(arrivals[k + 1], returned_at[k]) << "the scan after slow callback " << k;
    ++checked;
  }
  EXPECT_GE(checked, 4) << "too few slow callbacks to judge";
}

}  // namespace legd::testing
