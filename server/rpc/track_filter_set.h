#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "base/mutex.h"
#include "server/rpc/track_filter.h"
#include "server/rpc/variant_lease.h"

namespace legd::rpc {

// The tracks topic's variants for filters by place (a range or a region):
// unlike a frame or confirmed_only, these take any of millions of values,
// so they cannot be numbered in advance. Each distinct filter in use holds
// one numbered slot, starting at kFirstVariant; the slot is shared by all
// streams that asked for the same filter and freed when the last lease on
// it is dropped. At most `capacity` filters are served at once, so a client
// cannot make the scan thread build unboundedly many frames. Thread-safe;
// a lease may outlive the set.
class TrackFilterSet {
 public:
  // Variants below are a frame and confirmed_only alone
  // (LivePublisher::TrackVariant).
  static constexpr int kFirstVariant = 6;
  static constexpr size_t kDefaultCapacity = 64;

  explicit TrackFilterSet(size_t capacity = kDefaultCapacity);

  // A topic variant for the filter, held while `hold` lives.
  using Lease = VariantLease;
  // RESOURCE_EXHAUSTED, reason TOO_MANY_FILTERS, when `capacity` other
  // filters are in use.
  absl::StatusOr<Lease> Acquire(const TrackFilter& filter);

  // The filter of a leased variant; none for a free one. A variant being
  // published always has a holder: the topic's snapshot of its subscribers
  // keeps their writers, and with them their leases, until it is done.
  std::optional<TrackFilter> Find(int variant) const;

  // Filters in use.
  size_t size() const;

 private:
  struct Slot {
    TrackFilter filter;
    size_t holders = 0;  // 0: free
  };
  struct State {
    mutable legd::Mutex mu;
    std::vector<Slot> slots ABSL_GUARDED_BY(mu);
  };
  static void Release(State* state, size_t slot);

  const size_t capacity_;
  const std::shared_ptr<State> state_;
};

}  // namespace legd::rpc
