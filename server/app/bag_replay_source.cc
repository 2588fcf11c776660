#include "server/app/bag_replay_source.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace legd {

void BagReplaySource::Run() {
  auto ds = drivers::LoadAnnotatedBag(uri_.path, uri_.topic);
  if (!ds.ok()) {
    on_state_(v1::COMPONENT_STATE_FAILED, std::string(ds.status().message()));
    return;
  }
  on_state_(v1::COMPONENT_STATE_RUNNING,
            absl::StrCat("bag://", uri_.path, " (", ds->frames.size(), " scans at ", uri_.rate,
                         "x)"));
  const MonoTime start = RealClock::SteadyNow();
  const absl::Time bag0 = ds->frames.empty() ? absl::Time() : ds->frames.front().bag_time;
  for (size_t k = 0; k < ds->frames.size(); ++k) {
    const auto& f = ds->frames[k];
    if (!SleepUntil(start + (f.bag_time - bag0) / uri_.rate)) return;
    on_frame_(f, k);
  }
  on_state_(v1::COMPONENT_STATE_STOPPED, absl::StrCat("bag://", uri_.path, ": end of bag after ",
                                       ds->frames.size(), " scans"));
}

}  // namespace legd
