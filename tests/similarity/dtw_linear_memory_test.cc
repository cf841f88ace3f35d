#include "similarity/dtw_linear_memory.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mocap
