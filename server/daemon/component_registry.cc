#include "server/daemon/component_registry.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "google/protobuf/util/time_util.h"
#include "server/common/logging.h"

namespace legd::daemon {

std::string ComponentStateName(v1::ComponentState state) {
  return std::string(absl::StripPrefix(v1::ComponentState_Name(state), "COMPONENT_STATE_"));
}

namespace {

// legd_component_state's `state` label: the enum's name in lower case.
std::string StateLabel(v1::ComponentState state) {
  return absl::AsciiStrToLower(ComponentStateName(state));
}

std::vector<std::string> StateLabels() {
  std::vector<std::string> out;
  for (int s = v1::ComponentState_MIN; s <= v1::ComponentState_MAX; ++s) {
    if (v1::ComponentState_IsValid(s) && s != v1::COMPONENT_STATE_UNSPECIFIED) {
      out.push_back(StateLabel(static_cast<v1::ComponentState>(s)));
    }
  }
  return out;
}

}  // namespace

ComponentRegistry::ComponentRegistry(const Clock* clock, metrics::Registry* metrics)
    : clock_(clock),
      state_gauge_(
          metrics->NewGaugeFamily("legd_component_state",
                                  "1 for each component's current state (starting, running, "
                                  "degraded, failed, stopped), 0 for the others")),
      state_labels_(StateLabels()) {}

int ComponentRegistry::AddChangeListener(ChangeListener listener) {
  legd::MutexLock lock(&listener_mu_);
  const int id = next_listener_++;
  listeners_.emplace(id, std::move(listener));
  return id;
}

void ComponentRegistry::RemoveChangeListener(int id) {
  legd::MutexLock lock(&listener_mu_);
  listeners_.erase(id);
}

void ComponentRegistry::Set(const std::string& name, v1::ComponentState state,
                            const std::string& detail) {
  Entry now;
  {
    legd::MutexLock lock(&mu_);
    Entry& e = entries_[name];
    if (e.name == name && e.state == state && e.detail == detail) return;
    const bool changed = e.name != name || e.state != state;
    e.name = name;
    e.state = state;
    e.detail = detail;
    if (changed) e.since = clock_->Now();
    // Under the lock: two threads setting one component leave one state at 1.
    if (changed) {
      auto set = state_sets_.find(name);
      if (set == state_sets_.end()) {
        set = state_sets_
                  .try_emplace(name, state_gauge_, metrics::Labels{{"component", name}},
                               state_labels_)
                  .first;
      }
      set->second.Set(StateLabel(state));
    }
    // A running part refreshes its detail (rates, counts) often; only a
    // change of state, or news while not running, is worth a log line.
    if (!changed && state == v1::COMPONENT_STATE_RUNNING) return;
    now = e;
  }
  {
    legd::MutexLock lock(&listener_mu_);
    for (const auto& [id, listener] : listeners_) listener(now);
  }
  auto log = common::GetLogger("daemon");
  const std::string line =
      absl::StrCat(name, " is ", ComponentStateName(state), detail.empty() ? "" : ": ", detail);
  if (state == v1::COMPONENT_STATE_FAILED) {
    log->error(line);
  } else if (state == v1::COMPONENT_STATE_DEGRADED) {
    log->warn(line);
  } else {
    log->info(line);
  }
}

std::vector<ComponentRegistry::Entry> ComponentRegistry::Snapshot() const {
  legd::MutexLock lock(&mu_);
  std::vector<Entry> out;
  out.reserve(entries_.size());
  for (const auto& [name, e] : entries_) out.push_back(e);
  return out;
}

std::string ComponentRegistry::Summary() const {
  const auto entries = Snapshot();
  return absl::StrJoin(entries, " ", [](std::string* out, const Entry& e) {
    absl::StrAppend(out, e.name, "=", ComponentStateName(e.state));
  });
}

v1::ComponentStatus ComponentRegistry::Entry::ToProto() const {
  v1::ComponentStatus m;
  m.set_name(name);
  m.set_state(state);
  m.set_detail(detail);
  *m.mutable_since() =
      google::protobuf::util::TimeUtil::NanosecondsToTimestamp(absl::ToUnixNanos(since));
  return m;
}

}  // namespace legd::daemon
