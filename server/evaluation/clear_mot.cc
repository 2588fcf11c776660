#include "server/evaluation/clear_mot.h"

#include <cmath>
#include <limits>

#include "server/tracking/hungarian.h"

namespace legd::evaluation {

MotConventions MotConventions::PyMotMetrics(double threshold) {
  MotConventions c;
  c.threshold = threshold;
  c.inclusive = true;
  c.keep = Keep::kLastFrame;
  c.transfer_is_switch = false;
  return c;
}

MotConventions MotConventions::Bernardin2007(double threshold) {
  MotConventions c;
  c.threshold = threshold;
  c.inclusive = true;
  c.keep = Keep::kAnyEarlierFrame;
  c.transfer_is_switch = true;
  return c;
}

MotConventions MotConventions::Leigh2015() {
  MotConventions c;
  c.threshold = 0.75;
  c.inclusive = false;
  c.keep = Keep::kAnyEarlierFrame;
  c.transfer_is_switch = true;
  return c;
}

const char* MotEventTypeName(MotEventType t) {
  switch (t) {
    case MotEventType::kMatch:
      return "MATCH";
    case MotEventType::kSwitch:
      return "SWITCH";
    case MotEventType::kTransfer:
      return "TRANSFER";
    case MotEventType::kAscend:
      return "ASCEND";
    case MotEventType::kMigrate:
      return "MIGRATE";
    case MotEventType::kMiss:
      return "MISS";
    case MotEventType::kFalsePositive:
      return "FP";
  }
  return "?";
}

double MotSummary::mota() const {
  const double errors = static_cast<double>(misses + false_positives + switches);
  if (ground_truth == 0) {
    return errors > 0 ? -std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::quiet_NaN();
  }
  return 1.0 - errors / static_cast<double>(ground_truth);
}

double MotSummary::motp() const {
  const int64_t n = detections();
  return n > 0 ? distance_sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

ClearMotAccumulator::ClearMotAccumulator(const MotConventions& c, Records records)
    : conv_(c), keep_records_(records == Records::kAll) {}

bool ClearMotAccumulator::Pairable(double d) const {
  if (!std::isfinite(d)) return false;
  return conv_.inclusive ? d <= conv_.threshold : d < conv_.threshold;
}

void ClearMotAccumulator::UpdatePositions(int64_t frame, const std::vector<MotObject>& gt_in,
                                          const std::vector<MotObject>& hyp_in) {
  const auto in_window = [&](const MotObject& o) {
    if (!conv_.bearing_window_rad) return true;
    const double b = std::atan2(o.y, o.x);
    return b >= conv_.bearing_window_rad->first && b <= conv_.bearing_window_rad->second;
  };
  std::vector<MotObject> gt, hyp;
  for (const auto& o : gt_in) {
    if (in_window(o)) gt.push_back(o);
  }
  for (const auto& h : hyp_in) {
    if (in_window(h)) hyp.push_back(h);
  }
  std::vector<int64_t> oids, hids;
  Eigen::MatrixXd d(gt.size(), hyp.size());
  for (size_t i = 0; i < gt.size(); ++i) {
    oids.push_back(gt[i].id);
    for (size_t j = 0; j < hyp.size(); ++j) {
      d(i, j) = std::hypot(gt[i].x - hyp[j].x, gt[i].y - hyp[j].y);
    }
  }
  for (const auto& h : hyp) hids.push_back(h.id);
  UpdateDistances(frame, oids, hids, d);
}

void ClearMotAccumulator::UpdateDistances(int64_t frame, const std::vector<int64_t>& oids,
                                          const std::vector<int64_t>& hids,
                                          const Eigen::MatrixXd& dist_in) {
  const int n = static_cast<int>(oids.size()), m = static_cast<int>(hids.size());
  Eigen::MatrixXd dist(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      dist(i, j) =
          Pairable(dist_in(i, j)) ? dist_in(i, j) : std::numeric_limits<double>::quiet_NaN();
    }
  }
  ++frames_;
  sum_.ground_truth += n;
  sum_.predictions += m;
  std::vector<bool> o_done(n, false), h_done(m, false);
  auto record = [&](MotEventType t, std::optional<int64_t> o, std::optional<int64_t> h, double d) {
    if (keep_records_) events_.push_back({frame, t, o, h, d});
  };
  auto correspond = [&](int i, int j) {
    const int64_t o = oids[i], h = hids[j];
    o_done[i] = h_done[j] = true;
    obj_to_hyp_[o] = h;
    hyp_to_obj_[h] = o;
    last_match_[o] = frame;
    hyp_seen_matched_[h] = true;
    sum_.distance_sum += dist(i, j);
  };

  // 1. Keep earlier correspondences that are still pairable.
  for (int i = 0; i < n; ++i) {
    const auto prev = obj_to_hyp_.find(oids[i]);
    if (prev == obj_to_hyp_.end()) continue;
    if (conv_.keep == MotConventions::Keep::kLastFrame &&
        !(have_last_frame_ && last_match_[oids[i]] == last_frame_)) {
      continue;
    }
    for (int j = 0; j < m; ++j) {
      if (h_done[j] || hids[j] != prev->second) continue;
      if (std::isfinite(dist(i, j))) {
        record(MotEventType::kMatch, oids[i], hids[j], dist(i, j));
        ++sum_.matches;
        correspond(i, j);
      }
      break;
    }
  }

  // 2. Optimal assignment of the rest.
  Eigen::MatrixXd rest = dist;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (o_done[i] || h_done[j]) rest(i, j) = std::numeric_limits<double>::quiet_NaN();
    }
  }
  for (const auto& [i, j] : tracking::SolveAssignment(rest)) {
    const int64_t o = oids[i], h = hids[j];
    const auto om = obj_to_hyp_.find(o);
    const bool is_switch = om != obj_to_hyp_.end() && om->second != h;
    const auto hm = hyp_to_obj_.find(h);
    const bool is_transfer = hm != hyp_to_obj_.end() && hm->second != o;
    if (is_switch && !hyp_seen_matched_.count(h)) {
      record(MotEventType::kAscend, o, h, dist(i, j));
      ++sum_.ascends;
    }
    if (is_transfer) {
      if (!last_match_.count(o)) {
        record(MotEventType::kMigrate, o, h, dist(i, j));
        ++sum_.migrates;
      }
      record(MotEventType::kTransfer, o, h, dist(i, j));
      ++sum_.transfers;
    }
    const bool counts_as_switch = is_switch || (conv_.transfer_is_switch && is_transfer);
    record(counts_as_switch ? MotEventType::kSwitch : MotEventType::kMatch, o, h, dist(i, j));
    ++(counts_as_switch ? sum_.switches : sum_.matches);
    correspond(i, j);
  }

  // 3. Misses and false positives.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < n; ++i) {
    if (!o_done[i]) {
      record(MotEventType::kMiss, oids[i], std::nullopt, nan);
      ++sum_.misses;
    }
    if (keep_records_) tracked_history_[oids[i]].push_back(o_done[i]);
  }
  for (int j = 0; j < m; ++j) {
    if (!h_done[j]) {
      record(MotEventType::kFalsePositive, std::nullopt, hids[j], nan);
      ++sum_.false_positives;
    }
  }
  last_frame_ = frame;
  have_last_frame_ = true;
}

MotSummary ClearMotAccumulator::Summary() const {
  MotSummary s = sum_;
  s.frames = frames_;
  // A fragmentation: a tracked-to-missed change between an object's first
  // and last tracked frame (py-motmetrics num_fragmentations).
  s.fragmentations = 0;
  for (const auto& [id, h] : tracked_history_) {
    int first = -1, last = -1;
    for (int k = 0; k < static_cast<int>(h.size()); ++k) {
      if (h[k]) {
        if (first < 0) first = k;
        last = k;
      }
    }
    for (int k = first + 1; first >= 0 && k <= last; ++k) s.fragmentations += h[k - 1] && !h[k];
  }
  return s;
}

}  // namespace legd::evaluation
