#include "drivers/motors/diff_drive_odometry.h"

#include <cmath>

namespace legd::motors {

void DiffDriveOdometry::Update(double left_m, double right_m) {
  if (started_) {
    const double dl = left_m - last_left_, dr = right_m - last_right_;
    const double ds = (dl + dr) / 2, dyaw = (dr - dl) / track_width_;
    const double mid = yaw_ + dyaw / 2;
    x_ += ds * std::cos(mid);
    y_ += ds * std::sin(mid);
    yaw_ = std::remainder(yaw_ + dyaw, 2 * M_PI);
  }
  started_ = true;
  last_left_ = left_m;
  last_right_ = right_m;
}

}  // namespace legd::motors
