#include "tools/train/roc.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace legd::train {

double RocAuc(const std::vector<double>& pos, const std::vector<double>& neg) {
  if (pos.empty() || neg.empty()) return 0.5;
  // Rank-sum with average ranks for ties.
  std::vector<std::pair<double, bool>> all;
  all.reserve(pos.size() + neg.size());
  for (double s : pos) all.push_back({s, true});
  for (double s : neg) all.push_back({s, false});
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double rank_sum = 0;
  for (size_t i = 0; i < all.size();) {
    size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double avg_rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (size_t k = i; k < j; ++k) {
      if (all[k].second) rank_sum += avg_rank;
    }
    i = j;
  }
  const double np = static_cast<double>(pos.size()), nn = static_cast<double>(neg.size());
  return (rank_sum - np * (np + 1) / 2) / (np * nn);
}

double TprAtFpr(const std::vector<double>& pos, const std::vector<double>& neg, double fpr) {
  if (pos.empty()) return 0;
  if (neg.empty()) return 1;
  std::vector<double> n = neg;
  std::sort(n.begin(), n.end(), std::greater<double>());
  // The threshold: a score strictly above the (k+1)-th highest negative lets
  // at most k = floor(fpr * |neg|) negatives through.
  const size_t k = static_cast<size_t>(std::floor(fpr * static_cast<double>(n.size())));
  const double thr = k < n.size() ? n[k] : -INFINITY;
  size_t tp = 0;
  for (double s : pos) tp += s > thr;
  return static_cast<double>(tp) / static_cast<double>(pos.size());
}

}  // namespace legd::train
