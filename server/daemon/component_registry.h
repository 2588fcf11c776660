#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "base/clock.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "base/state_set.h"
#include "legd/v1/daemon.pb.h"

namespace legd::daemon {

// The state of each part of the daemon, for GetStatus, the heartbeat and the
// legd_component_state gauges (one series per state). Every change is logged once: one line per
// state change, never per scan. Thread-safe.
class ComponentRegistry {
 public:
  struct Entry {
    std::string name;
    v1::ComponentState state = v1::COMPONENT_STATE_UNSPECIFIED;
    std::string detail;
    absl::Time since;
    // As Daemon.GetStatus, the recording and the live view report it.
    v1::ComponentStatus ToProto() const;
  };

  ComponentRegistry(const Clock* clock, metrics::Registry* metrics);

  // Records a state and detail. Logs on a change of state, and on a new
  // detail while not RUNNING (a running part's detail refreshes its rates).
  void Set(const std::string& name, v1::ComponentState state, const std::string& detail = "");

  // Called after every logged change (the ones Set logs), outside the
  // registry's lock, with the entry as it now is; must not block (the
  // recorder, the Foxglove connection). Returns an id for
  // RemoveChangeListener, which waits out a call in progress.
  using ChangeListener = std::function<void(const Entry& entry)>;
  int AddChangeListener(ChangeListener listener);
  void RemoveChangeListener(int id);

  // All components in name order.
  std::vector<Entry> Snapshot() const;

  // "grpc_server=RUNNING metrics=RUNNING ..." for the heartbeat line.
  std::string Summary() const;

 private:
  const Clock* clock_;
  metrics::Family<metrics::Gauge>* state_gauge_;
  const std::vector<std::string> state_labels_;  // legd_component_state's `state` values
  mutable legd::Mutex mu_;
  std::map<std::string, Entry> entries_ ABSL_GUARDED_BY(mu_);
  std::map<std::string, metrics::StateSet> state_sets_ ABSL_GUARDED_BY(mu_);  // by component
  legd::Mutex listener_mu_;
  std::map<int, ChangeListener> listeners_ ABSL_GUARDED_BY(listener_mu_);
  int next_listener_ ABSL_GUARDED_BY(listener_mu_) = 1;
};

// "RUNNING" for COMPONENT_STATE_RUNNING, etc.
std::string ComponentStateName(v1::ComponentState state);

}  // namespace legd::daemon
