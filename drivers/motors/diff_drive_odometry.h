#pragma once

namespace legd::motors {

// Dead reckoning of a differential drive from its wheels' travel: each
// update moves the pose by the mean travel along the mid-step heading and
// turns it by the travel difference over the track width. Pure.
class DiffDriveOdometry {
 public:
  explicit DiffDriveOdometry(double track_width_m) : track_width_(track_width_m) {}

  // Cumulative travel of each wheel, metres (the first call only sets the origin).
  void Update(double left_m, double right_m);

  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }

 private:
  double track_width_;
  bool started_ = false;
  double last_left_ = 0, last_right_ = 0;
  double x_ = 0, y_ = 0, yaw_ = 0;
};

}  // namespace legd::motors
