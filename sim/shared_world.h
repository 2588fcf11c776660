#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "base/mutex.h"
#include "legd/v1/scenario.pb.h"
#include "sim/world.h"

namespace legd::sim {

// One simulated world that several mounted LiDARs scan (front and back, say):
// each scene advances it to its own clock (never back) and remembers which
// people its latest scan hit, so every scene's ground truth is everyone any
// of them sees - the people the tracker, fed by all of them, should report.
// Thread-safe: each scene renders on its emulator's thread.
class SharedWorld {
 public:
  SharedWorld(const v1::Scenario& scenario, uint32_t seed) : world_(scenario, seed), seed_(seed) {}

  // A new view's index (0, 1, ...).
  int AddView() {
    legd::MutexLock l(&mu_);
    hits_.emplace_back();
    return static_cast<int>(hits_.size()) - 1;
  }

  legd::Mutex& mu() ABSL_LOCK_RETURNED(mu_) { return mu_; }
  World& world() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return world_; }
  // What view `view`'s latest scan hit: points per person id.
  void SetHits(int view, std::map<uint32_t, int> hits) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    hits_[view] = std::move(hits);
  }
  // The most points any view's latest scan put on person `id`.
  int MostHits(uint32_t id) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    int most = 0;
    for (const auto& h : hits_) {
      if (auto it = h.find(id); it != h.end()) most = std::max(most, it->second);
    }
    return most;
  }
  uint32_t seed() const { return seed_; }

 private:
  legd::Mutex mu_;
  World world_ ABSL_GUARDED_BY(mu_);
  std::vector<std::map<uint32_t, int>> hits_ ABSL_GUARDED_BY(mu_);
  const uint32_t seed_;
};

}  // namespace legd::sim
