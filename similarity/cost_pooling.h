// similarity/cost_pooling.h — a cost matrix reduced to a figure's resolution, from the whole matrix or from
// blocks of cells as they are computed, so that a figure of two long takes needs no M x N matrix.
//
// Cells are pooled in factor x factor blocks, factor the smallest integer that brings both sides within
// max_side (factor 1: a copy). The last block of a row or column pools the cells it has. A pooled cell is the
// mean or the minimum of its cells (the minimum keeps a narrow valley of low cost, such as a path, visible
// at any factor; the mean shows the typical cost). Cells never added (outside a DTW band, say) leave their
// pooled cell NaN when none of its cells was added.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "similarity/cost_matrix.h"

namespace mocap {

enum class CostPooling { kMean, kMin };
const char* CostPoolingName(CostPooling pooling);  // "mean", "min".

struct PooledCostMatrix {
  int source_rows = 0, source_cols = 0;  // The matrix pooled (frames of A, frames of B).
  int rows = 0, cols = 0;                // Pooled cells.
  int factor = 1;                        // Each pooled cell covers up to factor x factor cells.
  CostPooling pooling = CostPooling::kMean;
  std::vector<double> values;  // rows * cols, row-major; row 0 pools source rows [0, factor).
  // Over the cells added: their number, and the smallest and largest cost (NaN when none).
  std::int64_t cells_added = 0;
  double cost_min = 0, cost_max = 0;
};

// Accumulates blocks of a rows x cols matrix. Add() from one thread at a time; each cell at most once (a
// cell added twice counts twice in a mean).
class CostPooler {
 public:
  // max_side >= 1; rows, cols >= 1. Throws std::invalid_argument otherwise.
  CostPooler(int rows, int cols, int max_side, CostPooling pooling);
  // Cells [i0, i1) x [j0, j1) of the matrix, block(i - i0, j - j0) at block[(i - i0) * stride + (j - j0)].
  void Add(int i0, int i1, int j0, int j1, const double* block, Eigen::Index stride);
  PooledCostMatrix Result() const;

 private:
  PooledCostMatrix pooled_;
  std::vector<double> sums_;
  std::vector<std::int32_t> counts_;
  double min_, max_;
};

// The whole matrix at once.
PooledCostMatrix PoolCostMatrix(const CostMatrix& cost, int max_side, CostPooling pooling);
// Every cell of a LocalCost, computed in blocks of 64 rows and pooled as they come: the figure of a matrix
// that is never held (one row block of memory).
PooledCostMatrix PoolLocalCost(const LocalCost& cost, int max_side, CostPooling pooling);

}  // namespace mocap
