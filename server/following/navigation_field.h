#pragma once

#include <utility>
#include <vector>

namespace legd::following {

// How far the robot must drive through free space to get from a point to
// within `goal_radius_m` of a goal: a navigation function (Brock and
// Khatib's global dynamic window) on a local grid around the robot and the
// goal, free space being the plane minus the obstacle points inflated by
// the robot's clearance. The detour choice ranks its candidate moves by it,
// so that driving round a post counts as progress although it first leads
// away from the goal, where the straight-line distance would keep the robot
// waiting in front of the post. Only a ranking: whether a move is safe is
// the swept path's to say. Robot frame (the robot at the origin). Pure.
class NavigationField {
 public:
  struct Options {
    double resolution_m = 0.1;
    double clearance_m = 0.45;     // footprint radius + margin
    double goal_radius_m = 1.0;    // the goal region: within this of the goal
    double border_m = 1.5;         // grid margin around the robot and the goal
    double max_half_extent_m = 8;  // a farther goal is clamped to this for the grid's extent
  };

  NavigationField(const std::vector<std::pair<double, double>>& obstacles, double goal_x_m,
                  double goal_y_m, const Options& options);

  // Path length from (x, y) to the goal region; +inf where no free path
  // leads there, inside an inflated obstacle or outside the grid.
  double DistanceM(double x_m, double y_m) const;

  // Whether any free cell next to the robot leads to the goal region.
  bool reachable() const;

 private:
  // Cells: column and row of a point (possibly outside the grid), centre of a cell.
  int Column(double x_m) const;
  int Row(double y_m) const;
  double CentreX(int i) const;
  double CentreY(int j) const;
  int Index(double x_m, double y_m) const;  // -1 outside

  double resolution_m_;
  double x0_m_ = 0, y0_m_ = 0;  // the grid's lower-left corner
  int nx_ = 0, ny_ = 0;
  std::vector<float> distance_m_;
};

}  // namespace legd::following
