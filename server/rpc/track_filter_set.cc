#include "server/rpc/track_filter_set.h"

#include "absl/strings/str_cat.h"
#include "proto/status_details.h"

namespace legd::rpc {

TrackFilterSet::TrackFilterSet(size_t capacity)
    : capacity_(capacity), state_(std::make_shared<State>()) {}

absl::StatusOr<TrackFilterSet::Lease> TrackFilterSet::Acquire(const TrackFilter& filter) {
  size_t index;
  {
    legd::MutexLock l(&state_->mu);
    std::vector<Slot>& slots = state_->slots;
    std::optional<size_t> same, free;
    for (size_t i = 0; i < slots.size(); ++i) {
      if (slots[i].holders > 0 && slots[i].filter == filter) same = i;
      if (slots[i].holders == 0 && !free) free = i;
    }
    if (same) {
      index = *same;
    } else if (free) {
      index = *free;
    } else if (slots.size() < capacity_) {
      index = slots.size();
      slots.emplace_back();
    } else {
      return WithReason(absl::ResourceExhaustedError(absl::StrCat(
                            capacity_,
                            " distinct StreamTracks range or region filters are in use; "
                            "ask for one of them, or close a stream")),
                        kReasonTooManyFilters, {{"max_track_filters", absl::StrCat(capacity_)}});
    }
    slots[index].filter = filter;
    ++slots[index].holders;
  }
  // The deleter keeps the state alive, so a stream may end after the set.
  std::shared_ptr<State> state = state_;
  std::shared_ptr<const void> hold(static_cast<const void*>(state.get()),
                                   [state, index](const void*) { Release(state.get(), index); });
  return Lease{kFirstVariant + static_cast<int>(index), std::move(hold)};
}

void TrackFilterSet::Release(State* state, size_t slot) {
  legd::MutexLock l(&state->mu);
  --state->slots[slot].holders;
}

std::optional<TrackFilter> TrackFilterSet::Find(int variant) const {
  const int index = variant - kFirstVariant;
  legd::MutexLock l(&state_->mu);
  if (index < 0 || static_cast<size_t>(index) >= state_->slots.size()) return std::nullopt;
  const Slot& s = state_->slots[static_cast<size_t>(index)];
  if (s.holders == 0) return std::nullopt;
  return s.filter;
}

size_t TrackFilterSet::size() const {
  legd::MutexLock l(&state_->mu);
  size_t n = 0;
  for (const Slot& s : state_->slots) n += s.holders > 0 ? 1 : 0;
  return n;
}

}  // namespace legd::rpc
