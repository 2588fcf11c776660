#pragma once

#include "absl/status/status.h"

namespace legd {

// Puts the calling thread under SCHED_FIFO at `priority` (1..99), so a
// busy machine - hundreds of stream clients, navigation beside legd -
// cannot delay it behind ordinary threads. Needs CAP_SYS_NICE (root, or
// systemd's AmbientCapabilities=CAP_SYS_NICE / LimitRTPRIO): without it,
// PERMISSION_DENIED and the thread keeps its normal priority.
absl::Status RaiseThreadToRealtime(int priority);

}  // namespace legd
