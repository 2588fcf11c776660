#pragma once

// Waiting, in real time, for another thread that acts on a fake clock: the
// decision is the fake clock's; only noticing it takes real time.

#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace legd::testing {

// Polls `done` every millisecond for at most `bound` of real time; whether
// it came true.
template <typename Done>
bool Eventually(Done done, absl::Duration bound = absl::Seconds(5)) {
  for (absl::Duration waited; waited < bound && !done(); waited += absl::Milliseconds(1)) {
    absl::SleepFor(absl::Milliseconds(1));
  }
  return done();
}

// Real time for another thread to act on a clock just advanced, if it
// would: before a check that nothing happened.
inline void Settle() { absl::SleepFor(absl::Milliseconds(20)); }

}  // namespace legd::testing
