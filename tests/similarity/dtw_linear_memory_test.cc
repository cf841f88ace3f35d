#include "similarity/dtw_linear_memory.h"

#include <gtest/gtest.h>

#include "similarity/cost_pooling.h"
#include "similarity/pose_features.h"
#include "tests/similarity/dtw_reference.h"
#include "tests/similarity/synthetic_motion.h"

namespace mocap {
namespace {

// Forward and backward sums add the same costs in another order than the full DTW.
constexpr double kLinearMemoryCostTolerance = 1e-10;

TEST(DtwLinearMemory, PathEqualsTheFullMatrixPathOnRandomMatrices) {
  LinearMemoryDtwOptions small;
  small.base_case_cells = 16;  // Force deep recursion.
  small.chunk_rows = 3;
  int seed = 300;
  for (const DtwStepWeights& w : {DtwStepWeights{}, DtwStepWeights{1, 1, 2}}) {
    for (auto [rows, cols] : {std::pair{1, 9}, {9, 1}, {2, 30}, {37, 23}, {64, 100}, {101, 64}}) {
      const CostMatrix c = testing::RandomCostMatrix(rows, cols, seed++);
      DtwOptions options;
      options.step_weights = w;
      const DtwResult full = Dtw(c, options);
      LinearMemoryDtwSummary summary;
      const DtwResult linear = DtwLinearMemory(*MakeMatrixCost(c), options, small, &summary);
      EXPECT_EQ(linear.path, full.path) << rows << "x" << cols;
      EXPECT_NEAR(linear.total_cost, full.total_cost, kLinearMemoryCostTolerance) << rows << "x" << cols;
      if (rows * cols > 64) {
        EXPECT_GT(summary.max_depth, 1);
      }
    }
  }
}

TEST(DtwLinearMemory, HonoursTheBand) {
  const CostMatrix c = testing::RandomCostMatrix(120, 90, 9);
  DtwOptions options;
  options.constraint = DtwConstraint::kSakoeChibaBand;
  options.band_radius = 6;
  LinearMemoryDtwOptions small;
  small.base_case_cells = 64;
  const DtwResult full = Dtw(c, options);
  const DtwResult linear = DtwLinearMemory(*MakeMatrixCost(c), options, small);
  EXPECT_EQ(linear.path, full.path);
  EXPECT_NEAR(linear.total_cost, full.total_cost, kLinearMemoryCostTolerance);
}

TEST(DtwLinearMemory, WorksOnLocalCostsComputedOnDemand) {
  const KinematicModel model = testing::SmallBody();
  const PoseFeatures a = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 150, 41));
  const PoseFeatures b = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 170, 41));
  CostOptions options;
  options.measure = CostMeasure::kPoints;
  const CostMatrix c = ComputeCostMatrix(a, b, options);
  LinearMemoryDtwOptions small;
  small.base_case_cells = 500;
  const DtwResult full = Dtw(c);
  const DtwResult linear = DtwLinearMemory(*MakeLocalCost(a, b, options), {}, small);
  EXPECT_EQ(linear.path, full.path);
  EXPECT_NEAR(linear.total_cost, full.total_cost, 1e-9 * full.total_cost);
}

// A base case larger than a chunk streams its costs: several chunks of rows and the path's costs fetched again.
TEST(DtwLinearMemory, StreamedBaseCaseEqualsTheFullDtw) {
  int seed = 700;
  for (auto [rows, cols] : {std::pair{5, 300}, {300, 5}, {257, 190}}) {
    const CostMatrix c = testing::RandomCostMatrix(rows, cols, seed++);
    LinearMemoryDtwOptions one_case;
    one_case.base_case_cells = static_cast<std::int64_t>(rows) * cols;
    one_case.chunk_rows = 7;
    LinearMemoryDtwSummary summary;
    const DtwResult linear = DtwLinearMemory(*MakeMatrixCost(c), {}, one_case, &summary);
    const DtwResult full = Dtw(c);
    EXPECT_EQ(linear.path, full.path) << rows << "x" << cols;
    EXPECT_EQ(linear.total_cost, full.total_cost) << rows << "x" << cols;  // Same sums in the same order.
    EXPECT_EQ(summary.max_depth, 0);
    // Every cell once, then the path's cells again.
    EXPECT_EQ(summary.cost_cells_evaluated,
              static_cast<std::int64_t>(rows) * cols + static_cast<std::int64_t>(linear.path.size()));
  }
}

// The first level's blocks cover every cell once, split or not, with and without a band: pooling them gives
// the pooled full matrix.
TEST(DtwLinearMemory, FirstPassObserverSeesEveryCellOnce) {
  const CostMatrix c = testing::RandomCostMatrix(130, 170, 77);
  for (const std::int64_t base_cells : {std::int64_t{200}, std::int64_t{130 * 170}}) {
    CostPooler pooler(130, 170, 40, CostPooling::kMean);
    LinearMemoryDtwOptions options;
    options.base_case_cells = base_cells;
    options.chunk_rows = 9;
    options.observe_first_pass = [&](int i0, int i1, int j0, int j1, const double* block,
                                     Eigen::Index stride) { pooler.Add(i0, i1, j0, j1, block, stride); };
    DtwLinearMemory(*MakeMatrixCost(c), {}, options);
    const PooledCostMatrix seen = pooler.Result();
    const PooledCostMatrix whole = PoolCostMatrix(c, 40, CostPooling::kMean);
    EXPECT_EQ(seen.cells_added, 130 * 170) << base_cells;
    ASSERT_EQ(seen.values.size(), whole.values.size());
    for (std::size_t k = 0; k < seen.values.size(); ++k)
      EXPECT_NEAR(seen.values[k], whole.values[k], 1e-12) << base_cells << " cell " << k;
    EXPECT_EQ(seen.cost_min, c.minCoeff());
    EXPECT_EQ(seen.cost_max, c.maxCoeff());
  }
}

// The budget sets the base case: a budget that holds M N / 4 bytes of directions solves without division; a
// smaller one divides; one below the solver's own rows is refused with the bytes it needs.
TEST(DtwLinearMemory, BudgetSetsTheBaseCase) {
  constexpr int kRows = 400, kCols = 500;
  const CostMatrix c = testing::RandomCostMatrix(kRows, kCols, 5);
  LinearMemoryDtwOptions whole;
  whole.base_case_cells = kRows * kCols;
  const std::int64_t all = LinearMemoryDtwBytes(kRows, kCols, whole);
  const LinearMemoryDtwOptions roomy = LinearMemoryDtwOptionsForBudget(kRows, kCols, all);
  EXPECT_EQ(roomy.base_case_cells, kRows * kCols);
  EXPECT_LE(LinearMemoryDtwBytes(kRows, kCols, roomy), all);
  LinearMemoryDtwSummary roomy_summary, tight_summary;
  const DtwResult a = DtwLinearMemory(*MakeMatrixCost(c), {}, roomy, &roomy_summary);
  EXPECT_EQ(roomy_summary.max_depth, 0);
  const std::int64_t floor = LinearMemoryDtwBytes(kRows, kCols, {});
  const LinearMemoryDtwOptions tight = LinearMemoryDtwOptionsForBudget(kRows, kCols, floor);
  EXPECT_LT(tight.base_case_cells, kRows * kCols);
  const DtwResult b = DtwLinearMemory(*MakeMatrixCost(c), {}, tight, &tight_summary);
  EXPECT_GT(tight_summary.max_depth, 0);
  EXPECT_EQ(a.path, b.path);
  EXPECT_NEAR(a.total_cost, b.total_cost, kLinearMemoryCostTolerance);
  try {
    LinearMemoryDtwOptionsForBudget(kRows, kCols, floor - 1);
    ADD_FAILURE() << "a budget below the solver's floor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(floor)), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap
