#include "drivers/bag/bag_replay_source.h"

#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace legd::drivers {

void BagReplaySource::Run() {
  auto ds = LoadAnnotatedBag(uri_.path, uri_.topic);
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

absl::Status RegisterBagSource(SourceRegistry* registry) {
  return registry->Register(
      "bag", "bag://PATH[?topic=/scan&rate=1.0]",
      [](const SourceUri& uri, SourceContext context) -> absl::StatusOr<std::unique_ptr<ScanSourceInterface>> {
        auto bag = BagUriFrom(uri);
        if (!bag.ok()) return bag.status();
        // Checked now so a wrong path stops start-up; the bag itself loads
        // on the source thread, so Start returns at once.
        if (!std::ifstream(bag->path).good()) {
          return absl::NotFoundError(absl::StrCat("cannot read bag '", bag->path, "'"));
        }
        return std::make_unique<BagReplaySource>(*std::move(bag), std::move(context.on_frame),
                                                 std::move(context.on_state));
      });
}

}  // namespace legd::drivers
