#include "server/app/bag_replay_source.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace legd {

BagReplaySource::BagReplaySource(drivers::BagUri uri, FrameCallback on_frame,
                                 StateCallback on_state)
    : uri_(std::move(uri)), on_frame_(std::move(on_frame)), on_state_(std::move(on_state)) {}

BagReplaySource::~BagReplaySource() { Stop(); }

void BagReplaySource::Start() { thread_ = std::thread([this] { Run(); }); }

void BagReplaySource::Stop() {
  {
    absl::MutexLock lock(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

bool BagReplaySource::SleepUntil(absl::Time t) {
  absl::MutexLock lock(&mu_);
  mu_.AwaitWithDeadline(absl::Condition(&stop_), t);
  return !stop_;
}

void BagReplaySource::Run() {
  auto ds = drivers::LoadAnnotatedBag(uri_.path, uri_.topic);
  if (!ds.ok()) {
    on_state_(false, true, std::string(ds.status().message()));
    return;
  }
  on_state_(true, false,
            absl::StrCat("bag://", uri_.path, " (", ds->frames.size(), " scans at ", uri_.rate,
                         "x)"));
  const absl::Time wall0 = absl::Now();
  const absl::Time bag0 = ds->frames.empty() ? absl::Time() : ds->frames.front().bag_time;
  for (size_t k = 0; k < ds->frames.size(); ++k) {
    const auto& f = ds->frames[k];
    const absl::Time due = wall0 + (f.bag_time - bag0) / uri_.rate;
    if (!SleepUntil(due)) return;
    on_frame_(f, k, *ds);
  }
  on_state_(false, false, absl::StrCat("bag://", uri_.path, ": end of bag after ",
                                       ds->frames.size(), " scans"));
}

}  // namespace legd
