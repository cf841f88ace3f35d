#include "reconstruct/optimal_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace mocap {
namespace {

double TotalCost(const Eigen::MatrixXd& cost, const std::vector<int>& assignment, double unassigned) {
  double total = 0;
  int paired = 0;
  for (std::size_t r = 0; r < assignment.size(); ++r)
    if (assignment[r] >= 0) total += cost(r, assignment[r]), ++paired;
  return total + unassigned * (cost.rows() - paired + cost.cols() - paired) / 2;
}

// Every partial injection of rows into columns, by recursion: the exact optimum to compare with.
double BruteForce(const Eigen::MatrixXd& cost, double unassigned, int row, std::vector<bool>& used) {
  if (row == cost.rows()) {
    const int paired = static_cast<int>(std::count(used.begin(), used.end(), true));
    return unassigned * (cost.cols() - paired) / 2;
  }
  double best = unassigned / 2 + BruteForce(cost, unassigned, row + 1, used);
  for (int c = 0; c < cost.cols(); ++c) {
    if (used[c] || !(cost(row, c) < unassigned)) continue;
    used[c] = true;
    best = std::min(best, cost(row, c) + BruteForce(cost, unassigned, row + 1, used));
    used[c] = false;
  }
  return best;
}

TEST(OptimalAssignment, MatchesTheBruteForceOptimumOnRandomProblems) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
    Eigen::MatrixXd cost(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        cost(r, c) = uniform(rng) < 0.1 ? std::numeric_limits<double>::infinity() : uniform(rng);
    const double unassigned = 0.2 + uniform(rng);
    const std::vector<int> a = MinimumCostAssignment(cost, unassigned);
    ASSERT_EQ(a.size(), std::size_t(rows));
    std::vector<bool> seen(cols, false);
    for (int c : a) {
      if (c < 0) continue;
      EXPECT_FALSE(seen[c]) << "column used twice";
      seen[c] = true;
    }
    std::vector<bool> used(cols, false);
    EXPECT_NEAR(TotalCost(cost, a, unassigned), BruteForce(cost, unassigned, 0, used), 1e-12) << trial;
  }
}

TEST(OptimalAssignment, LeavesPairsAtOrAboveTheUnassignedCostUnpaired) {
  Eigen::MatrixXd cost(2, 2);
  cost << 0.5, 2, 2, 1.0;
  EXPECT_EQ(MinimumCostAssignment(cost, 1.0), (std::vector<int>{0, -1}));
  EXPECT_EQ(MinimumCostAssignment(Eigen::MatrixXd(0, 3), 1.0), std::vector<int>{});
  EXPECT_EQ(MinimumCostAssignment(Eigen::MatrixXd(2, 0), 1.0), (std::vector<int>{-1, -1}));
}

TEST(OptimalAssignment, RejectsNaNAndABadUnassignedCost) {
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_THROW(MinimumCostAssignment(cost, 0), std::invalid_argument);
  EXPECT_THROW(MinimumCostAssignment(cost, std::numeric_limits<double>::infinity()), std::invalid_argument);
  cost(1, 1) = std::nan("");
  EXPECT_THROW(MinimumCostAssignment(cost, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
