#include "similarity/cost_pooling.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/similarity/dtw_reference.h"

namespace mocap {
namespace {

TEST(CostPooling, MeanAndMinimumOfEachBlockWithPartialEdgeBlocks) {
  CostMatrix c(5, 7);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 7; ++j) c(i, j) = 10 * i + j;
  const PooledCostMatrix mean = PoolCostMatrix(c, 3, CostPooling::kMean);  // Factor 3: 2 x 3 cells.
  ASSERT_EQ(mean.factor, 3);
  ASSERT_EQ(mean.rows, 2);
  ASSERT_EQ(mean.cols, 3);
  EXPECT_DOUBLE_EQ(mean.values[0], 11);  // Rows 0-2, columns 0-2: mean 10 + 1.
  EXPECT_DOUBLE_EQ(mean.values[2], 16);  // Rows 0-2, column 6 alone: 10 + 6.
  EXPECT_DOUBLE_EQ(mean.values[5], 41);  // Rows 3-4, column 6: 35 + 6.
  const PooledCostMatrix min = PoolCostMatrix(c, 3, CostPooling::kMin);
  EXPECT_DOUBLE_EQ(min.values[0], 0);
  EXPECT_DOUBLE_EQ(min.values[4], 33);
  EXPECT_EQ(min.cost_min, 0);
  EXPECT_EQ(min.cost_max, 46);
  EXPECT_EQ(min.cells_added, 35);
}

TEST(CostPooling, BlocksInAnyOrderEqualTheWholeMatrixAndMissingCellsAreNaN) {
  const CostMatrix c = testing::RandomCostMatrix(61, 47, 3);
  CostPooler pooler(61, 47, 10, CostPooling::kMean);
  for (int strip = 60 / 13; strip >= 0; --strip) {  // Row strips bottom up, each in two column pieces.
    const int i0 = 13 * strip, i1 = std::min(61, i0 + 13);
    pooler.Add(i0, i1, 20, 47, c.row(i0).data() + 20, c.cols());
    pooler.Add(i0, i1, 0, 20, c.row(i0).data(), c.cols());
  }
  const PooledCostMatrix a = pooler.Result(), b = PoolCostMatrix(c, 10, CostPooling::kMean);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) EXPECT_NEAR(a.values[k], b.values[k], 1e-12);

  CostPooler partial(61, 47, 10, CostPooling::kMin);
  partial.Add(0, 7, 0, 7, c.data(), c.cols());  // Factor 7: the first pooled cell only.
  const PooledCostMatrix p = partial.Result();
  EXPECT_FALSE(std::isnan(p.values[0]));
  EXPECT_TRUE(std::isnan(p.values[1]));
  EXPECT_EQ(p.cells_added, 49);
}

// A LocalCost pooled block by block (a matrix never held) equals the pooled matrix.
TEST(CostPooling, LocalCostPooledByRowBlocksEqualsThePooledMatrix) {
  const CostMatrix c = testing::RandomCostMatrix(150, 90, 8);  // 150 rows: three blocks, the last partial.
  for (const CostPooling pooling : {CostPooling::kMean, CostPooling::kMin}) {
    const PooledCostMatrix a = PoolLocalCost(*MakeMatrixCost(c), 20, pooling),
                           b = PoolCostMatrix(c, 20, pooling);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t k = 0; k < a.values.size(); ++k) EXPECT_NEAR(a.values[k], b.values[k], 1e-12) << k;
    EXPECT_EQ(a.cells_added, 150 * 90);
    EXPECT_EQ(a.cost_max, c.maxCoeff());
  }
}

TEST(CostPooling, RejectsBlocksOutsideTheMatrix) {
  CostPooler pooler(4, 4, 2, CostPooling::kMean);
  const double cells[4] = {1, 2, 3, 4};
  EXPECT_THROW(pooler.Add(3, 5, 0, 2, cells, 2), std::invalid_argument);
  EXPECT_THROW(CostPooler(0, 4, 2, CostPooling::kMean), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
