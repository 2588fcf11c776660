#include "server/tracking/constant_velocity_kalman.h"

#include <cmath>
#include <random>

#include "gtest/gtest.h"

namespace legd::tracking {
namespace {

TEST(ConstantVelocityKalmanTest, TheTraceBoundNeverRejectsAPairInsideTheGate) {
  // The association rejects pairs farther than gate * sqrt(trace S) without
  // the full distance: that must be exact for any covariance the filter
  // reaches, so no pair inside the gate is ever rejected that way.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), dt(0.01, 0.5);
  int near_bound = 0;
  for (int track = 0; track < 200; ++track) {
    ConstantVelocityKalman kf(u(rng), u(rng), 0.5 + std::abs(u(rng)),
                              0.02 + 0.1 * std::abs(u(rng)));
    for (int step = 0; step < 30; ++step) {
      kf.Predict(dt(rng));
      if (step % 3 != 2) kf.Update(kf.x() + 0.2 * u(rng), kf.y() + 0.2 * u(rng));
      const double spread = 0.1 * std::abs(u(rng));
      const double gate = 1 + 3 * std::abs(u(rng));
      const double reject_d2 = gate * gate * kf.InnovationTrace(spread) * (1 + 1e-9);
      for (int k = 0; k < 20; ++k) {
        const double a = M_PI * u(rng), d = std::sqrt(reject_d2) * (1 + 0.5 * std::abs(u(rng)));
        const double mx = kf.x() + d * std::cos(a), my = kf.y() + d * std::sin(a);
        EXPECT_GT(kf.Mahalanobis(mx, my, spread), gate);
        if (kf.Mahalanobis(mx, my, spread) < 1.45 * gate) ++near_bound;
      }
    }
  }
  // Within the sqrt 2 an isotropic S leaves: the test probes near the bound.
  EXPECT_GT(near_bound, 0);
}

TEST(ConstantVelocityKalmanTest, PredictsAlongItsVelocityAndTightensOnUpdates) {
  ConstantVelocityKalman kf(0, 0, 0.5, 0.05);
  for (int i = 1; i <= 20; ++i) {
    kf.Predict(0.1);
    kf.Update(0.1 * i, 0);  // 1 m/s along x
  }
  EXPECT_NEAR(kf.vx(), 1.0, 0.1);
  EXPECT_NEAR(kf.vy(), 0.0, 0.1);
  const double settled = kf.PositionStd();
  kf.Predict(1.0);
  EXPECT_NEAR(kf.x(), 3.0, 0.2);
  EXPECT_GT(kf.PositionStd(), settled) << "a prediction without a measurement widens";
}

}  // namespace
}  // namespace legd::tracking
