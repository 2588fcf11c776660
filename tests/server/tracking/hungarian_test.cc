#include "server/tracking/hungarian.h"

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace legd::tracking {
namespace {

constexpr double kNo = std::numeric_limits<double>::quiet_NaN();

using Pairs = std::vector<std::pair<int, int>>;

double CostWithMisses(const Eigen::MatrixXd& c, const Pairs& pairs, double row_miss,
                      double col_miss) {
  double total = row_miss * (c.rows() - static_cast<double>(pairs.size())) +
                 col_miss * (c.cols() - static_cast<double>(pairs.size()));
  for (const auto& [i, j] : pairs) total += c(i, j);
  return total;
}

// Visits every partial matching (each row unmatched or on a free allowed
// column), by recursion over the rows.
void Enumerate(const Eigen::MatrixXd& c, int row, std::vector<bool>* used, Pairs* cur,
               const std::function<void(const Pairs&)>& visit) {
  if (row == c.rows()) {
    visit(*cur);
    return;
  }
  Enumerate(c, row + 1, used, cur, visit);
  for (int j = 0; j < c.cols(); ++j) {
    if ((*used)[j] || !std::isfinite(c(row, j))) continue;
    (*used)[j] = true;
    cur->emplace_back(row, j);
    Enumerate(c, row + 1, used, cur, visit);
    cur->pop_back();
    (*used)[j] = false;
  }
}

Eigen::MatrixXd RandomCost(std::mt19937* rng, int rows, int cols, double forbidden_fraction) {
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd c(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) c(i, j) = u(*rng) < forbidden_fraction ? kNo : 3 * u(*rng);
  }
  return c;
}

bool IsMatching(const Eigen::MatrixXd& c, const Pairs& pairs) {
  std::vector<bool> row(c.rows()), col(c.cols());
  for (const auto& [i, j] : pairs) {
    if (row[i] || col[j] || !std::isfinite(c(i, j))) return false;
    row[i] = col[j] = true;
  }
  return true;
}

TEST(HungarianTest, MostPairsFirstThenLeastCost) {
  // Row 0 fits column 0 well; row 1 reaches only column 0. Two pairs are
  // possible only with row 0 on its poor column 1.
  Eigen::MatrixXd c(2, 2);
  c << 0.5, 2.4, 2.0, kNo;
  EXPECT_EQ(SolveAssignment(c), (Pairs{{0, 1}, {1, 0}}));
}

TEST(HungarianTest, WithMissesAFarPairIsNotForcedToRaiseTheCount) {
  // The same: with a miss costing 1.25 a side, row 0 keeps its good column
  // and row 1 stays unmatched (0.5 + 3 x 1.25 = 4.25 against 4.4 + 0).
  Eigen::MatrixXd c(2, 2);
  c << 0.5, 2.4, 2.0, kNo;
  EXPECT_EQ(SolveAssignmentWithMisses(c, 1.25, 1.25), (Pairs{{0, 0}}));
}

TEST(HungarianTest, WithMissesAPairDearerThanBothMissesIsNotMade) {
  Eigen::MatrixXd c(1, 1);
  c << 2.6;
  EXPECT_TRUE(SolveAssignmentWithMisses(c, 1.25, 1.25).empty());
  c << 2.4;
  EXPECT_EQ(SolveAssignmentWithMisses(c, 1.25, 1.25), (Pairs{{0, 0}}));
}

TEST(HungarianTest, EmptyAndAllForbidden) {
  EXPECT_TRUE(SolveAssignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_TRUE(SolveAssignmentWithMisses(Eigen::MatrixXd(3, 0), 1, 1).empty());
  const Eigen::MatrixXd none = Eigen::MatrixXd::Constant(2, 3, kNo);
  EXPECT_TRUE(SolveAssignment(none).empty());
  EXPECT_TRUE(SolveAssignmentWithMisses(none, 1, 1).empty());
}

TEST(HungarianTest, BothAgreeWithExhaustiveSearchOnRandomMatrices) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = 1 + trial % 5, cols = 1 + (trial / 5) % 5;
    const Eigen::MatrixXd c = RandomCost(&rng, rows, cols, 0.4);
    const double row_miss = 0.4 + 0.2 * (trial % 7), col_miss = 0.3 + 0.25 * (trial % 3);
    size_t most = 0;
    double best_of_most = std::numeric_limits<double>::infinity();
    double best_with_misses = std::numeric_limits<double>::infinity();
    std::vector<bool> used(cols, false);
    Pairs cur;
    Enumerate(c, 0, &used, &cur, [&](const Pairs& p) {
      double sum = 0;
      for (const auto& [i, j] : p) sum += c(i, j);
      if (p.size() > most) {
        most = p.size();
        best_of_most = sum;
      } else if (p.size() == most) {
        best_of_most = std::min(best_of_most, sum);
      }
      best_with_misses = std::min(best_with_misses, CostWithMisses(c, p, row_miss, col_miss));
    });
    const Pairs plain = SolveAssignment(c);
    ASSERT_TRUE(IsMatching(c, plain)) << "trial " << trial;
    ASSERT_EQ(plain.size(), most) << "trial " << trial;
    double sum = 0;
    for (const auto& [i, j] : plain) sum += c(i, j);
    EXPECT_NEAR(sum, most == 0 ? 0.0 : best_of_most, 1e-9) << "trial " << trial;
    const Pairs with = SolveAssignmentWithMisses(c, row_miss, col_miss);
    ASSERT_TRUE(IsMatching(c, with)) << "trial " << trial;
    EXPECT_NEAR(CostWithMisses(c, with, row_miss, col_miss), best_with_misses, 1e-9)
        << "trial " << trial;
  }
}

TEST(HungarianTest, WithMissesSolvesSeparateGroupsAsOneProblemWould) {
  // Two groups of rows and columns with no allowed pair between them, and
  // a row and a column that reach nothing.
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(5, 5, kNo);
  c(0, 3) = 0.2;
  c(0, 4) = 0.1;
  c(1, 4) = 0.3;
  c(3, 0) = 1.0;
  c(4, 0) = 0.9;
  c(4, 1) = 0.5;
  EXPECT_EQ(SolveAssignmentWithMisses(c, 1.0, 1.0), (Pairs{{0, 3}, {1, 4}, {3, 0}, {4, 1}}));
}

}  // namespace
}  // namespace legd::tracking
