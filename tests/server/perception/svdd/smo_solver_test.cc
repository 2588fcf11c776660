#include "server/perception/svdd/smo_solver.h"

#include <cmath>
#include <random>

#include "Eigen/Dense"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/perception/svdd/kernel.h"

namespace legd::perception {
namespace {

using ::testing::HasSubstr;

double Objective(const SmoProblem& p, const std::vector<double>& a) {
  const int n = static_cast<int>(a.size());
  double f = 0;
  for (int i = 0; i < n; ++i) {
    f -= p.label[i] * a[i] * p.kernel(i, i);
    for (int j = 0; j < n; ++j) f += p.label[i] * a[i] * p.label[j] * a[j] * p.kernel(i, j);
  }
  return f;  // = 1/2 a^T Q a + p^T a
}

// Exhaustive active-set search: every assignment of each a_i to {0, C_i,
// free}, the equality-constrained QP on the free set by its KKT system, the
// best feasible point. Exact for small n.
double BruteForceMinimum(const SmoProblem& p) {
  const int n = static_cast<int>(p.label.size());
  double best = INFINITY;
  int combos = 1;
  for (int i = 0; i < n; ++i) combos *= 3;
  for (int code = 0; code < combos; ++code) {
    std::vector<int> state(n);
    for (int i = 0, c = code; i < n; ++i, c /= 3) state[i] = c % 3;
    std::vector<int> free;
    std::vector<double> a(n, 0);
    double fixed_sum = 0;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 1) a[i] = p.upper[i];
      if (state[i] == 2) free.push_back(i);
      if (state[i] != 2) fixed_sum += p.label[i] * a[i];
    }
    const int m = static_cast<int>(free.size());
    if (m > 0) {
      // Minimise over free a_F: 1/2 a^T Q a + p^T a, y_F^T a_F = 1 - fixed_sum.
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m + 1, m + 1);
      Eigen::VectorXd b = Eigen::VectorXd::Zero(m + 1);
      for (int r = 0; r < m; ++r) {
        const int i = free[r];
        double lin = -p.label[i] * p.kernel(i, i);
        for (int j = 0; j < n; ++j) {
          if (state[j] != 2) lin += 2 * p.label[i] * p.label[j] * p.kernel(i, j) * a[j];
        }
        for (int c = 0; c < m; ++c)
          A(r, c) = 2 * p.label[i] * p.label[free[c]] * p.kernel(i, free[c]);
        A(r, m) = p.label[i];
        A(m, r) = p.label[i];
        b(r) = -lin;
      }
      b(m) = 1 - fixed_sum;
      const Eigen::VectorXd s = A.completeOrthogonalDecomposition().solve(b);
      if (!((A * s - b).norm() < 1e-8)) continue;
      for (int r = 0; r < m; ++r) a[free[r]] = s(r);
    } else if (std::abs(fixed_sum - 1) > 1e-12) {
      continue;
    }
    bool ok = true;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      ok = ok && a[i] >= -1e-9 && a[i] <= p.upper[i] + 1e-9;
      sum += p.label[i] * a[i];
    }
    if (ok && std::abs(sum - 1) < 1e-8) best = std::min(best, Objective(p, a));
  }
  return best;
}

SmoProblem RandomProblem(std::mt19937* rng, int n, bool with_outliers, double c) {
  std::normal_distribution<double> g(0, 1);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> X(n, 2);
  for (int i = 0; i < n; ++i) X.row(i) << g(*rng), g(*rng);
  SmoProblem p;
  p.kernel = GramMatrix(KernelType::kRbf, 0.5, X);
  for (int i = 0; i < n; ++i) {
    const bool outlier = with_outliers && i >= n - 2;
    p.label.push_back(outlier ? -1 : 1);
    p.upper.push_back(c * (outlier ? 0.5 : 1.0) * (0.5 + 0.5 * (i % 3) / 2.0));
  }
  return p;
}

void ExpectKkt(const SmoProblem& p, const SmoResult& r, double tol) {
  // With b = R^2 - W: targets inside (a = 0) have D <= R^2, on the boundary
  // (free) D = R^2, outside (a = C) D >= R^2; outliers the other way round.
  const int n = static_cast<int>(r.alpha.size());
  Eigen::VectorXd ya(n);
  for (int i = 0; i < n; ++i) ya(i) = p.label[i] * r.alpha[i];
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    sum += ya(i);
    const double d = p.kernel(i, i) - 2 * p.kernel.row(i).dot(ya) + r.self_term;
    const double slack = p.label[i] * (d - r.r_squared);  // > 0: on the wrong side
    if (r.alpha[i] <= 0) {
      EXPECT_LE(slack, tol) << i;
    } else if (r.alpha[i] >= p.upper[i]) {
      EXPECT_GE(slack, -tol) << i;
    } else {
      EXPECT_NEAR(slack, 0, tol) << i;
    }
    EXPECT_GE(r.alpha[i], 0);
    EXPECT_LE(r.alpha[i], p.upper[i] + 1e-12);
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(SmoSolverTest, MatchesBruteForceAndKktOnSmallProblems) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const bool outliers = trial % 2 == 1;
    const SmoProblem p = RandomProblem(&rng, 6, outliers, trial % 4 < 2 ? 0.4 : 1.0);
    SmoOptions o;
    o.tolerance = 1e-10;
    auto r = SolveSvddDual(p, o);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_TRUE(r->converged);
    EXPECT_NEAR(Objective(p, r->alpha), BruteForceMinimum(p), 1e-7) << "trial " << trial;
    ExpectKkt(p, *r, 1e-6);
  }
}

TEST(SmoSolverTest, LinearKernelLargeCIsTheMinimumEnclosingBall) {
  // Square corners plus an inner point: the ball is centred at (1, 1), radius^2 2.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> X(5, 2);
  X << 0, 0, 2, 0, 0, 2, 2, 2, 1.2, 0.9;
  SmoProblem p;
  p.kernel = GramMatrix(KernelType::kLinear, 0, X);
  p.label.assign(5, 1);
  p.upper.assign(5, 1e6);
  SmoOptions o;
  o.tolerance = 1e-12;
  auto r = SolveSvddDual(p, o);
  ASSERT_TRUE(r.ok());
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int i = 0; i < 5; ++i) centre += r->alpha[i] * X.row(i).transpose();
  EXPECT_NEAR(centre.x(), 1.0, 1e-6);
  EXPECT_NEAR(centre.y(), 1.0, 1e-6);
  EXPECT_NEAR(r->r_squared, 2.0, 1e-6);
  EXPECT_NEAR(r->alpha[4], 0.0, 1e-9);  // interior point is no support vector

  // Obtuse triangle: the ball has the longest edge as diameter.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> T(3, 2);
  T << 0, 0, 4, 0, 2, 0.5;
  p.kernel = GramMatrix(KernelType::kLinear, 0, T);
  p.label.assign(3, 1);
  p.upper.assign(3, 1e6);
  r = SolveSvddDual(p, o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->r_squared, 4.0, 1e-6);
  EXPECT_NEAR(r->alpha[2], 0.0, 1e-9);
}

TEST(SmoSolverTest, IdenticalPointsGiveZeroRadius) {
  SmoProblem p;
  p.kernel = Eigen::MatrixXd::Ones(4, 4);  // RBF of identical points
  p.label.assign(4, 1);
  p.upper.assign(4, 0.5);
  auto r = SolveSvddDual(p, {});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->r_squared, 0.0, 1e-12);
  EXPECT_TRUE(std::isfinite(r->self_term));
}

TEST(SmoSolverTest, BadProblemsAreErrorsNotCrashes) {
  SmoProblem p;
  EXPECT_FALSE(SolveSvddDual(p, {}).ok());
  p.kernel = Eigen::MatrixXd::Identity(3, 3);
  p.label = {1, 1, 1};
  p.upper = {0.2, 0.2, 0.2};  // sums to 0.6 < 1
  auto r = SolveSvddDual(p, {});
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("infeasible"));
  p.upper = {1, 1};
  EXPECT_FALSE(SolveSvddDual(p, {}).ok());
  p.upper = {1, -1, 1};
  EXPECT_FALSE(SolveSvddDual(p, {}).ok());
  p.upper = {1, 1, 1};
  p.label = {1, 0, 1};
  EXPECT_FALSE(SolveSvddDual(p, {}).ok());
  p.label = {-1, -1, -1};
  EXPECT_FALSE(SolveSvddDual(p, {}).ok());  // no target
  p.label = {1, 1, 1};
  p.kernel(0, 1) = NAN;
  EXPECT_FALSE(SolveSvddDual(p, {}).ok());
}

TEST(SmoSolverTest, IterationCapIsReportedNotFatal) {
  std::mt19937 rng(3);
  const SmoProblem p = RandomProblem(&rng, 30, true, 0.2);
  SmoOptions o;
  o.max_iterations = 2;
  o.tolerance = 1e-12;
  auto r = SolveSvddDual(p, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->iterations, 2);
  EXPECT_FALSE(r->converged);
  EXPECT_GT(r->kkt_violation, 0);
}

}  // namespace
}  // namespace legd::perception
