#pragma once

#include "Eigen/Core"

namespace legd::tracking {

// Constant-velocity Kalman filter on state (x, y, vx, vy) in a fixed frame,
// with white-acceleration process noise and isotropic position measurements.
class ConstantVelocityKalman {
 public:
  ConstantVelocityKalman(double x, double y, double acceleration_noise_mps2,
                         double measurement_noise_m, double initial_speed_std_mps = 1.5);

  void Predict(double dt_s);
  void Update(double mx, double my);

  // Innovation covariance of a measurement with extra spread `extra_m`
  // (for gating), and the Mahalanobis distance of (mx, my) under it.
  double Mahalanobis(double mx, double my, double extra_m) const;
  // The trace of that innovation covariance (bounds its largest eigenvalue).
  double InnovationTrace(double extra_m) const;

  double x() const { return s_(0); }
  double y() const { return s_(1); }
  double vx() const { return s_(2); }
  double vy() const { return s_(3); }
  // Largest position standard deviation.
  double PositionStd() const;
  const Eigen::Matrix4d& covariance() const { return P_; }

 private:
  Eigen::Vector4d s_;
  Eigen::Matrix4d P_;
  double q_;  // acceleration variance
  double r_;  // measurement variance
};

}  // namespace legd::tracking
