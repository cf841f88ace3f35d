#include "similarity/cost_pooling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace mocap {

const char* CostPoolingName(CostPooling pooling) { return pooling == CostPooling::kMin ? "min" : "mean"; }

CostPooler::CostPooler(int rows, int cols, int max_side, CostPooling pooling)
    : min_(std::numeric_limits<double>::infinity()), max_(-std::numeric_limits<double>::infinity()) {
  MOCAP_CHECK(max_side >= 1, "cost pooling: max_side must be at least 1, got " << max_side);
  MOCAP_CHECK(rows >= 1 && cols >= 1, "cost pooling: empty matrix (" << rows << " x " << cols << ")");
  pooled_.source_rows = rows;
  pooled_.source_cols = cols;
  pooled_.pooling = pooling;
  pooled_.factor = std::max(1, (std::max(rows, cols) + max_side - 1) / max_side);
  pooled_.rows = (rows + pooled_.factor - 1) / pooled_.factor;
  pooled_.cols = (cols + pooled_.factor - 1) / pooled_.factor;
  const std::size_t n = static_cast<std::size_t>(pooled_.rows) * pooled_.cols;
  sums_.assign(n, pooling == CostPooling::kMin ? std::numeric_limits<double>::infinity() : 0.0);
  counts_.assign(n, 0);
}

void CostPooler::Add(int i0, int i1, int j0, int j1, const double* block, Eigen::Index stride) {
  MOCAP_CHECK(
      i0 >= 0 && i0 <= i1 && i1 <= pooled_.source_rows && j0 >= 0 && j0 <= j1 && j1 <= pooled_.source_cols,
      "cost pooling: block [" << i0 << ", " << i1 << ") x [" << j0 << ", " << j1 << ") outside the "
                              << pooled_.source_rows << " x " << pooled_.source_cols << " matrix");
  const int f = pooled_.factor;
  const bool take_min = pooled_.pooling == CostPooling::kMin;
  for (int i = i0; i < i1; ++i) {
    const double* row = block + static_cast<std::ptrdiff_t>(i - i0) * stride - j0;
    const std::size_t base = static_cast<std::size_t>(i / f) * pooled_.cols;
    for (int j = j0; j < j1;) {  // One pooled cell's run of columns at a time.
      const int end = std::min(j1, (j / f + 1) * f);
      double acc = take_min ? std::numeric_limits<double>::infinity() : 0.0;
      double lo = min_, hi = max_;
      for (int k = j; k < end; ++k) {
        const double c = row[k];
        acc = take_min ? std::min(acc, c) : acc + c;
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
      min_ = lo;
      max_ = hi;
      const std::size_t cell = base + static_cast<std::size_t>(j / f);
      sums_[cell] = take_min ? std::min(sums_[cell], acc) : sums_[cell] + acc;
      counts_[cell] += end - j;
      j = end;
    }
  }
  pooled_.cells_added += static_cast<std::int64_t>(i1 - i0) * (j1 - j0);
}

PooledCostMatrix CostPooler::Result() const {
  PooledCostMatrix result = pooled_;
  result.values.resize(sums_.size());
  for (std::size_t k = 0; k < sums_.size(); ++k) {
    if (counts_[k] == 0) {
      result.values[k] = std::numeric_limits<double>::quiet_NaN();
    } else {
      result.values[k] = pooled_.pooling == CostPooling::kMin ? sums_[k] : sums_[k] / counts_[k];
    }
  }
  const bool any = pooled_.cells_added > 0;
  result.cost_min = any ? min_ : std::numeric_limits<double>::quiet_NaN();
  result.cost_max = any ? max_ : std::numeric_limits<double>::quiet_NaN();
  return result;
}

PooledCostMatrix PoolCostMatrix(const CostMatrix& cost, int max_side, CostPooling pooling) {
  CostPooler pooler(static_cast<int>(cost.rows()), static_cast<int>(cost.cols()), max_side, pooling);
  pooler.Add(0, static_cast<int>(cost.rows()), 0, static_cast<int>(cost.cols()), cost.data(), cost.cols());
  return pooler.Result();
}

PooledCostMatrix PoolLocalCost(const LocalCost& cost, int max_side, CostPooling pooling) {
  constexpr int kRows = 64;
  const int rows = cost.Rows(), cols = cost.Cols();
  CostPooler pooler(rows, cols, max_side, pooling);
  std::vector<double> block;
  for (int i0 = 0; i0 < rows; i0 += kRows) {
    const int i1 = std::min(rows, i0 + kRows);
    block.resize(static_cast<std::size_t>(i1 - i0) * cols);
    cost.Block(i0, i1, 0, cols, block.data(), cols);
    pooler.Add(i0, i1, 0, cols, block.data(), cols);
  }
  return pooler.Result();
}

}  // namespace mocap
