#pragma once

#include <algorithm>
#include <deque>
#include <vector>

namespace legd::web {

// The last `size` latencies and their quantiles, for the status panel.
// Not thread-safe (the scan thread owns it).
class LatencyWindow {
 public:
  explicit LatencyWindow(size_t size = 200) : size_(size) {}
  void Add(double v) {
    values_.push_back(v);
    if (values_.size() > size_) values_.pop_front();
  }
  // 0 when empty.
  double Quantile(double q) const {
    if (values_.empty()) return 0;
    std::vector<double> v(values_.begin(), values_.end());
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }

 private:
  const size_t size_;
  std::deque<double> values_;
};

}  // namespace legd::web
