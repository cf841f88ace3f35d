// tests/similarity/dtw_reference.h — the plain textbook DTW (full accumulated matrix, explicit backtrack with
// the documented tie-break), the reference the fast variants are tested against.
#pragma once

#include <limits>
#include <random>

#include "similarity/dtw.h"

namespace mocap::testing {

inline DtwResult ReferenceDtw(const CostMatrix& c, const DtwStepWeights& w,
                              const DtwWindow* window = nullptr) {
  const int m = static_cast<int>(c.rows()), n = static_cast<int>(c.cols());
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(m, n, inf);
  auto allowed = [&](int i, int j) { return !window || window->Contains(i, j); };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!allowed(i, j)) continue;
      if (i == 0 && j == 0) {
        d(0, 0) = c(0, 0);
        continue;
      }
      double best = inf;
      if (i > 0 && j > 0) best = std::min(best, d(i - 1, j - 1) + w.diagonal * c(i, j));
      if (i > 0) best = std::min(best, d(i - 1, j) + w.vertical * c(i, j));
      if (j > 0) best = std::min(best, d(i, j - 1) + w.horizontal * c(i, j));
      d(i, j) = best;
    }
  }
  DtwResult r;
  r.total_cost = d(m - 1, n - 1);
  int i = m - 1, j = n - 1;
  r.path.push_back({i, j});
  while (i > 0 || j > 0) {
    const double diag = i > 0 && j > 0 ? d(i - 1, j - 1) + w.diagonal * c(i, j) : inf;
    const double vert = i > 0 ? d(i - 1, j) + w.vertical * c(i, j) : inf;
    const double hor = j > 0 ? d(i, j - 1) + w.horizontal * c(i, j) : inf;
    if (diag <= vert && diag <= hor) {
      --i, --j;
    } else if (vert <= hor) {
      --i;
    } else {
      --j;
    }
    r.path.push_back({i, j});
  }
  r.path = DtwPath(r.path.rbegin(), r.path.rend());
  return r;
}

inline CostMatrix RandomCostMatrix(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  CostMatrix c(rows, cols);
  for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = u(rng);
  return c;
}

}  // namespace mocap::testing
