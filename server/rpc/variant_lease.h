#pragma once

#include <memory>

namespace legd::rpc {

// A topic variant a stream holds for its life (TrackFilterSet's numbered
// filters; `hold` null for a variant that needs none).
struct VariantLease {
  int variant = 0;
  std::shared_ptr<const void> hold;
};

}  // namespace legd::rpc
