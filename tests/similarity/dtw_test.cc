#include "similarity/dtw.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/similarity/dtw_reference.h"

namespace mocap {
namespace {

// Both implementations add the same numbers in the same order along the optimal path.
constexpr double kCostTolerance = 1e-12;

TEST(Dtw, MatchesThePlainReferenceOnRandomMatrices) {
  int trial = 0;
  for (const DtwStepWeights& w : {DtwStepWeights{}, DtwStepWeights{1, 1, 2}, DtwStepWeights{1.5, 0.5, 1}}) {
    for (auto [rows, cols] : {std::pair{1, 1}, {1, 7}, {9, 1}, {23, 37}, {64, 50}}) {
      const CostMatrix c = testing::RandomCostMatrix(rows, cols, 100 + trial++);
      DtwOptions options;
      options.step_weights = w;
      const DtwResult fast = Dtw(c, options);
      const DtwResult reference = testing::ReferenceDtw(c, w);
      EXPECT_NEAR(fast.total_cost, reference.total_cost, kCostTolerance) << rows << "x" << cols;
      EXPECT_EQ(fast.path, reference.path) << rows << "x" << cols;
      EXPECT_TRUE(IsWarpingPath(fast.path, rows, cols));
      EXPECT_NEAR(PathCost(c, fast.path, w), fast.total_cost, kCostTolerance);
      EXPECT_DOUBLE_EQ(fast.cost_per_path_cell, fast.total_cost / fast.path.size());
      EXPECT_DOUBLE_EQ(fast.cost_per_frame_sum, fast.total_cost / (rows + cols));
      EXPECT_NEAR(DtwDistance(c, options).total_cost, fast.total_cost, kCostTolerance);
    }
  }
}

TEST(Dtw, SelfDistanceIsZeroWithTheDiagonalPath) {
  // A self-similarity-like matrix: zero diagonal, and repeated poses (zero off the diagonal too) where the
  // tie-break must pick the diagonal.
  CostMatrix c = testing::RandomCostMatrix(30, 30, 5);
  c = (c + c.transpose()).eval();
  c.diagonal().setZero();
  c(3, 4) = c(4, 3) = 0;
  const DtwResult r = Dtw(c);
  EXPECT_EQ(r.total_cost, 0);
  ASSERT_EQ(r.path.size(), 30u);
  for (int k = 0; k < 30; ++k) EXPECT_EQ(r.path[k], (PathCell{k, k}));
}

TEST(Dtw, SymmetricStepsGiveTheSameDistanceBothWays) {
  const CostMatrix c = testing::RandomCostMatrix(40, 55, 6);
  const CostMatrix ct = c.transpose();
  for (const DtwStepWeights& w : {DtwStepWeights{}, DtwStepWeights{1, 1, 2}}) {
    DtwOptions options;
    options.step_weights = w;
    EXPECT_NEAR(Dtw(c, options).total_cost, Dtw(ct, options).total_cost, kCostTolerance);
  }
}

TEST(Dtw, TieBreakPrefersDiagonalThenVertical) {
  const CostMatrix zeros = CostMatrix::Zero(3, 4);
  const DtwResult r = Dtw(zeros);
  // All paths cost 0: backtracking from (2, 3) takes diagonals first: (2,3) (1,2) (0,1) then (0,0).
  const DtwPath expected = {{0, 0}, {0, 1}, {1, 2}, {2, 3}};
  EXPECT_EQ(r.path, expected);
}

TEST(Dtw, SakoeChibaBandIsSlantedToTheAspectRatio) {
  DtwOptions options;
  options.constraint = DtwConstraint::kSakoeChibaBand;
  options.band_radius = 3;
  const DtwWindow w = MakeDtwWindow(21, 41, options);  // Slope 2: the centre of row i is column 2 i.
  EXPECT_EQ(w.first[10], 17);
  EXPECT_EQ(w.last[10], 23);
  EXPECT_EQ(w.first[0], 0);
  EXPECT_EQ(w.last[20], 40);
  const CostMatrix c = testing::RandomCostMatrix(21, 41, 7);
  const DtwResult banded = Dtw(c, options);
  EXPECT_NEAR(banded.total_cost, testing::ReferenceDtw(c, {}, &w).total_cost, kCostTolerance);
  EXPECT_EQ(banded.path, testing::ReferenceDtw(c, {}, &w).path);
  for (const PathCell& cell : banded.path) EXPECT_TRUE(w.Contains(cell.a, cell.b));
  EXPECT_GE(banded.total_cost, Dtw(c).total_cost);
  EXPECT_NEAR(DtwDistance(c, options).total_cost, banded.total_cost, kCostTolerance);
}

TEST(Dtw, BandTooNarrowToConnectTheCornersIsAClearError) {
  DtwOptions options;
  options.constraint = DtwConstraint::kSakoeChibaBand;
  options.band_radius = 0;  // Slope 10/3: rows 3.33 columns apart cannot touch with radius 0.
  try {
    MakeDtwWindow(4, 11, options);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("smallest radius that does is 2"), std::string::npos) << e.what();
  }
  options.band_radius = 2;
  EXPECT_NO_THROW(MakeDtwWindow(4, 11, options));
}

TEST(Dtw, ItakuraParallelogramConstrainsSlopes) {
  DtwOptions options;
  options.constraint = DtwConstraint::kItakuraParallelogram;
  options.itakura_slope = 2;
  const DtwWindow w = MakeDtwWindow(41, 41, options);
  EXPECT_EQ(w.first[0], 0);
  EXPECT_EQ(w.last[0], 0);
  EXPECT_EQ(w.first[20],
            10);  // Lines of slope 1/2 from (0, 0) and slope 2 into (40, 40) meet the middle row.
  EXPECT_EQ(w.last[20], 30);
  const CostMatrix c = testing::RandomCostMatrix(41, 41, 8);
  const DtwResult r = Dtw(c, options);
  EXPECT_TRUE(IsWarpingPath(r.path, 41, 41));
  EXPECT_NEAR(r.total_cost, testing::ReferenceDtw(c, {}, &w).total_cost, kCostTolerance);
  EXPECT_THROW(MakeDtwWindow(10, 40, options), std::invalid_argument);  // Aspect 39/9 > 2.
}

TEST(Dtw, RejectsEmptyAndNonFiniteMatrices) {
  EXPECT_THROW(Dtw(CostMatrix(0, 5)), std::invalid_argument);
  CostMatrix c = CostMatrix::Ones(4, 4);
  c(2, 1) = std::nan("");
  EXPECT_THROW(Dtw(c), std::invalid_argument);
  EXPECT_THROW(DtwDistance(c), std::invalid_argument);
  DtwOptions options;
  options.step_weights.diagonal = -1;
  EXPECT_THROW(Dtw(CostMatrix::Ones(3, 3), options), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
