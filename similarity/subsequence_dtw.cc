#include "similarity/subsequence_dtw.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "similarity/dtw_kernel.h"

namespace mocap {

using internal::kInfinity;

void SubsequenceDtwOptions::Check() const {
  step_weights.Check();
  MOCAP_CHECK(num_matches >= 1, "num_matches must be >= 1, got " << num_matches);
}

SubsequenceDtwResult SubsequenceDtw(const CostMatrix& cost, const SubsequenceDtwOptions& options) {
  options.Check();
  MOCAP_CHECK(cost.rows() > 0 && cost.cols() > 0,
              "empty cost matrix (" << cost.rows() << " x " << cost.cols() << ")");
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  // Two bits per cell (dtw_kernel.h); row 0 is all start cells.
  const std::size_t row_bytes = internal::DirBytes(cols);
  std::vector<std::uint8_t> dirs(rows * row_bytes, 0xff);
  internal::DtwRowRing ring(cols);
  double* first = ring.Last();
  first[0] = kInfinity;
  for (int n = 0; n < cols; ++n) first[n + 1] = cost(0, n);  // Free start: every cell of row 0 starts a path.
  const bool finite = internal::AllFinite(first + 1, 0, cols - 1) &
                      internal::DtwRows(
                          1, rows, [](int) { return 0; }, [&](int) { return cols - 1; },
                          [&](int i) { return cost.row(i).data(); },
                          [&](int i) { return dirs.data() + i * row_bytes; }, options.step_weights, ring);
  MOCAP_CHECK(finite, "the cost matrix has non-finite entries (NaN or infinity in a motion?)");
  const double* cur = ring.Last();
  SubsequenceDtwResult result;
  result.matching_function = Eigen::Map<const Eigen::VectorXd>(cur + 1, cols);
  std::vector<int> order(cols);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return result.matching_function[x] < result.matching_function[y]; });
  std::vector<bool> taken(cols, false);
  for (int end : order) {
    if (static_cast<int>(result.matches.size()) >= options.num_matches) break;
    if (taken[end]) continue;
    DtwPath path = internal::Backtrack(
        rows - 1, end, [&](int i, int j) { return internal::DirOfCell(dirs.data() + i * row_bytes, 0, j); });
    const int start = path.front().b;
    bool overlaps = false;
    for (int n = start; n <= end && !overlaps; ++n) overlaps = taken[n];
    if (overlaps) continue;
    for (int n = start; n <= end; ++n) taken[n] = true;
    SubsequenceMatch match;
    match.start = start;
    match.end = end;
    match.cost = result.matching_function[end];
    match.cost_per_path_cell = match.cost / static_cast<double>(path.size());
    match.path = std::move(path);
    result.matches.push_back(std::move(match));
  }
  return result;
}

}  // namespace mocap
