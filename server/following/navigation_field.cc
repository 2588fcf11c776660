#include "server/following/navigation_field.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>

namespace legd::following {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

NavigationField::NavigationField(const std::vector<std::pair<double, double>>& obstacles,
                                 double goal_x_m, double goal_y_m, const Options& o)
    : resolution_m_(std::max(o.resolution_m, 1e-3)) {
  // The grid spans the robot and the goal (clipped to the maximum extent
  // around the robot) plus the border, so a way round behind either is in it.
  const double lim = o.max_half_extent_m;
  const double gx = std::clamp(goal_x_m, -lim, lim), gy = std::clamp(goal_y_m, -lim, lim);
  x0_m_ = std::min(0.0, gx) - o.border_m;
  y0_m_ = std::min(0.0, gy) - o.border_m;
  nx_ = static_cast<int>(std::ceil((std::max(0.0, gx) + o.border_m - x0_m_) / resolution_m_));
  ny_ = static_cast<int>(std::ceil((std::max(0.0, gy) + o.border_m - y0_m_) / resolution_m_));
  const size_t cells = static_cast<size_t>(nx_) * ny_;
  std::vector<uint8_t> blocked(cells, 0);  // bytes: faster to test than packed bits
  // Inflate by the clearance less half a cell's diagonal: a corridor the
  // footprint fits through must not be closed by the discretisation.
  const double inflate = std::max(0.0, o.clearance_m - 0.71 * resolution_m_);
  const int reach = static_cast<int>(std::ceil(inflate / resolution_m_));
  // Squared distances throughout: this runs over every obstacle's
  // neighbourhood and every cell, where hypot's care for overflow buys nothing.
  const double inflate2 = inflate * inflate, goal2 = o.goal_radius_m * o.goal_radius_m;
  for (const auto& [px, py] : obstacles) {
    const int ci = Column(px), cj = Row(py);
    if (ci < -reach || cj < -reach || ci >= nx_ + reach || cj >= ny_ + reach) continue;
    for (int j = std::max(0, cj - reach); j <= std::min(ny_ - 1, cj + reach); ++j) {
      for (int i = std::max(0, ci - reach); i <= std::min(nx_ - 1, ci + reach); ++i) {
        const size_t k = static_cast<size_t>(j) * nx_ + i;
        // A wall's points block the same cells many times over; test each once.
        const double dx = CentreX(i) - px, dy = CentreY(j) - py;
        if (!blocked[k] && dx * dx + dy * dy <= inflate2) blocked[k] = 1;
      }
    }
  }
  // Dijkstra from every free cell of the goal region, 8-connected.
  distance_m_.assign(cells, kInf);
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const int k = j * nx_ + i;
      const double dx = CentreX(i) - goal_x_m, dy = CentreY(j) - goal_y_m;
      if (!blocked[k] && dx * dx + dy * dy <= goal2) {
        distance_m_[k] = 0;
        open.push({0.f, k});
      }
    }
  }
  const float straight = static_cast<float>(resolution_m_),
              diagonal = static_cast<float>(resolution_m_ * M_SQRT2);
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > distance_m_[k]) continue;
    const int i = k % nx_, j = k / nx_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if ((di == 0 && dj == 0) || a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
        const int n = b * nx_ + a;
        if (blocked[n]) continue;
        const float nd = d + (di != 0 && dj != 0 ? diagonal : straight);
        if (nd < distance_m_[n]) {
          distance_m_[n] = nd;
          open.push({nd, n});
        }
      }
    }
  }
}

int NavigationField::Column(double x_m) const {
  return static_cast<int>(std::floor((x_m - x0_m_) / resolution_m_));
}
int NavigationField::Row(double y_m) const {
  return static_cast<int>(std::floor((y_m - y0_m_) / resolution_m_));
}
double NavigationField::CentreX(int i) const { return x0_m_ + (i + 0.5) * resolution_m_; }
double NavigationField::CentreY(int j) const { return y0_m_ + (j + 0.5) * resolution_m_; }

int NavigationField::Index(double x_m, double y_m) const {
  const int i = Column(x_m), j = Row(y_m);
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return -1;
  return j * nx_ + i;
}

double NavigationField::DistanceM(double x_m, double y_m) const {
  // The value of the cell the point is in. (Interpolating between cell
  // centres was tried: the 180-seed survey in docs/following.md did no
  // better with it.)
  const int k = Index(x_m, y_m);
  return k < 0 ? std::numeric_limits<double>::infinity() : distance_m_[k];
}

bool NavigationField::reachable() const {
  for (int dj = -1; dj <= 1; ++dj) {
    for (int di = -1; di <= 1; ++di) {
      if (std::isfinite(DistanceM(di * resolution_m_, dj * resolution_m_))) return true;
    }
  }
  return false;
}

}  // namespace legd::following
