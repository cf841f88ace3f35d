// reconstruct/optimal_assignment.cc — the Hungarian method on the padded square problem (see the header).
#include "reconstruct/optimal_assignment.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mocap {

std::vector<int> MinimumCostAssignment(const Eigen::MatrixXd& cost, double unassigned_cost) {
  if (!(unassigned_cost > 0) || !std::isfinite(unassigned_cost))
    throw std::invalid_argument("MinimumCostAssignment: unassigned_cost must be positive and finite");
  if (cost.hasNaN()) throw std::invalid_argument("MinimumCostAssignment: a cost is NaN");
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  const int n = rows + cols;
  std::vector<int> assignment(rows, -1);
  if (rows == 0 || cols == 0) return assignment;
  // Square matrix a (1-based below): real pairs (capped at a price that is never chosen over leaving both),
  // each row's own dummy column, each column's own dummy row, dummy-dummy pairs free.
  const double half = unassigned_cost / 2;
  const double never = 4 * unassigned_cost * n;  // Above any assignment that uses only allowed pairs.
  auto a = [&](int i, int j) -> double {         // 0-based i, j.
    if (i < rows && j < cols) return cost(i, j) < unassigned_cost ? cost(i, j) : never;
    if (i < rows) return j - cols == i ? half : never;
    if (j < cols) return i - rows == j ? half : never;
    return 0;
  };
  // Shortest augmenting paths with potentials u (rows), v (columns); p[j] is the row matched to column j.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0);
  std::vector<int> p(n + 1, 0), way(n + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> min_v(n + 1, inf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double reduced = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < min_v[j]) min_v[j] = reduced, way[j] = j0;
        if (min_v[j] < delta) delta = min_v[j], j1 = j;
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          min_v[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= cols; ++j) {
    const int i = p[j] - 1;
    if (i >= 0 && i < rows && cost(i, j - 1) < unassigned_cost) assignment[i] = j - 1;
  }
  return assignment;
}

}  // namespace mocap
