#include "server/tracking/constant_velocity_kalman.h"

#include <algorithm>
#include <cmath>

#include "Eigen/Dense"

namespace legd::tracking {

ConstantVelocityKalman::ConstantVelocityKalman(double x, double y, double accel, double meas,
                                               double speed_std)
    : q_(accel * accel), r_(meas * meas) {
  s_ << x, y, 0, 0;
  P_.setZero();
  P_(0, 0) = P_(1, 1) = r_;
  P_(2, 2) = P_(3, 3) = speed_std * speed_std;
}

void ConstantVelocityKalman::Predict(double dt) {
  if (!(dt > 0)) return;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  s_ = F * s_;
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = dt4 / 4 * q_;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = dt3 / 2 * q_;
  Q(2, 2) = Q(3, 3) = dt2 * q_;
  P_ = F * P_ * F.transpose() + Q;
}

void ConstantVelocityKalman::Update(double mx, double my) {
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + r_ * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
  const Eigen::Vector2d innovation(mx - s_(0), my - s_(1));
  s_ += K * innovation;
  Eigen::Matrix4d I_KH = Eigen::Matrix4d::Identity();
  I_KH.leftCols<2>() -= K;
  // Joseph form keeps P symmetric and positive under rounding.
  P_ = I_KH * P_ * I_KH.transpose() + r_ * K * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

double ConstantVelocityKalman::Mahalanobis(double mx, double my, double extra) const {
  const double rr = std::sqrt(r_) + extra;
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + rr * rr * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d v(mx - s_(0), my - s_(1));
  return std::sqrt(std::max(0.0, v.dot(S.inverse() * v)));
}

double ConstantVelocityKalman::InnovationTrace(double extra) const {
  const double rr = std::sqrt(r_) + extra;
  return P_(0, 0) + P_(1, 1) + 2 * rr * rr;
}

double ConstantVelocityKalman::PositionStd() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(P_.topLeftCorner<2, 2>());
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

}  // namespace legd::tracking
