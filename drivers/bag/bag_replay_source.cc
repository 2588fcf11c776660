#include "drivers/bag/bag_replay_source.h"

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "base/status_macros.h"
#include "proto/uri_fields.h"

namespace legd::bag {

void BagReplaySource::Run() {
  auto ds = LoadAnnotatedBag(uri_.path, uri_.topic);
  if (!ds.ok()) {
    on_state_(v1::COMPONENT_STATE_FAILED, std::string(ds.status().message()));
    return;
  }
  on_state_(v1::COMPONENT_STATE_RUNNING, absl::StrCat("bag://", uri_.path, " (", ds->frames.size(),
                                                      " scans at ", uri_.rate, "x)"));
  const MonoTime start = RealClock::SteadyNow();
  const absl::Time bag0 = ds->frames.empty() ? absl::Time() : ds->frames.front().bag_time;
  for (size_t k = 0; k < ds->frames.size(); ++k) {
    const auto& f = ds->frames[k];
    if (!SleepUntil(start + (f.bag_time - bag0) / uri_.rate)) return;
    on_frame_(f, k);
  }
  on_state_(v1::COMPONENT_STATE_STOPPED,
            absl::StrCat("bag://", uri_.path, ": end of bag after ", ds->frames.size(), " scans"));
}

absl::Status RegisterBagSource(source::SourceRegistry* registry) {
  return registry->Register(source::TypedSourceKind<v1::BagSourceConfig>(
      "bag", "bag://PATH[?topic=/scan&rate=1.0]", v1::SourceConfig::kBag,
      &v1::SourceConfig::mutable_bag, &v1::SourceConfig::bag,
      [](const SourceUri& uri) -> absl::StatusOr<v1::BagSourceConfig> {
        if (uri.path.empty()) return absl::InvalidArgumentError("bag:// needs a file: bag://PATH");
        v1::BagSourceConfig c;
        c.set_path(uri.path);
        RETURN_IF_ERROR(SetFieldsFromUriParams("bag", uri.params, {"path"}, &c));
        return c;
      },
      [](const v1::BagSourceConfig& c, source::SourceContext context)
          -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
        // Checked now so a wrong path stops start-up; the bag itself loads
        // on the source thread, so Start returns at once.
        std::error_code ec;
        if (!std::filesystem::exists(c.path(), ec)) {
          return absl::NotFoundError(absl::StrCat("cannot read bag '", c.path(), "'"));
        }
        return std::make_unique<BagReplaySource>(BagUri{c.path(), c.topic(), c.rate()},
                                                 std::move(context.on_frame),
                                                 std::move(context.on_state));
      }));
}

}  // namespace legd::bag
