#include "drivers/mcap/mcap_replay_source.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "drivers/mcap/mcap_files.h"
#include "drivers/mcap/recorded_scans.h"
#include "proto/uri_fields.h"

namespace legd::mcap_replay {

void McapReplaySource::Run() {
  const std::string name = absl::StrCat("mcap://", config_.path());
  auto scans = RecordedScans::Open(config_.path(), config_.sensor());
  if (!scans.ok()) {
    on_state_(v1::COMPONENT_STATE_FAILED, std::string(scans.status().message()));
    return;
  }
  on_state_(v1::COMPONENT_STATE_RUNNING, absl::StrCat(name, " (", (*scans)->files().size(),
                                                      " file(s) at ", config_.rate(), "x)"));
  const MonoTime start = RealClock::SteadyNow();
  absl::Time first;
  size_t k = 0;
  for (;; ++k) {
    auto next = (*scans)->Next();
    if (!next.ok()) {
      on_state_(v1::COMPONENT_STATE_FAILED,
                absl::StrCat(next.status().message(), " (after ", k, " scans)"));
      return;
    }
    if (!next->has_value()) break;
    const ScanFrame& f = **next;
    if (k == 0) first = f.bag_time;
    if (!SleepUntil(start + (f.bag_time - first) / config_.rate())) return;
    on_frame_(f, k);
  }
  const auto& problems = (*scans)->problems();
  on_state_(
      v1::COMPONENT_STATE_STOPPED,
      absl::StrCat(name, ": end of recording after ", k, " scans",
                   problems.empty() ? "" : absl::StrCat(" (", absl::StrJoin(problems, "; "), ")")));
}

absl::Status RegisterMcapSource(source::SourceRegistry* registry) {
  return registry->Register(source::TypedSourceKind<v1::McapSourceConfig>(
      "mcap", "mcap://PATH.mcap[?rate=1.0&sensor=NAME]", v1::SourceConfig::kMcap,
      &v1::SourceConfig::mutable_mcap, &v1::SourceConfig::mcap,
      [](const SourceUri& uri) -> absl::StatusOr<v1::McapSourceConfig> {
        if (uri.path.empty())
          return absl::InvalidArgumentError("mcap:// needs a file: mcap://PATH.mcap");
        v1::McapSourceConfig c;
        c.set_path(uri.path);
        RETURN_IF_ERROR(SetFieldsFromUriParams("mcap", uri.params, {"path"}, &c));
        return c;
      },
      [](const v1::McapSourceConfig& c, source::SourceContext context)
          -> absl::StatusOr<std::unique_ptr<source::ScanSourceInterface>> {
        // Checked now so a wrong path stops start-up.
        if (auto files = FindMcapRecording(c.path()); !files.ok()) return files.status();
        return std::make_unique<McapReplaySource>(c, std::move(context.on_frame),
                                                  std::move(context.on_state));
      }));
}

}  // namespace legd::mcap_replay
