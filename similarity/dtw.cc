#include "similarity/dtw.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/error.h"
#include "similarity/dtw_kernel.h"

namespace mocap {

void DtwStepWeights::Check() const {
  MOCAP_CHECK(std::isfinite(vertical) && std::isfinite(horizontal) && std::isfinite(diagonal) &&
                  vertical >= 0 && horizontal >= 0 && diagonal >= 0,
              "step weights must be finite and non-negative, got " << vertical << "," << horizontal << ","
                                                                   << diagonal);
}

void DtwOptions::Check() const {
  step_weights.Check();
  MOCAP_CHECK(std::isfinite(band_radius) && band_radius >= 0,
              "band radius must be >= 0, got " << band_radius);
  MOCAP_CHECK(std::isfinite(itakura_slope) && itakura_slope > 1,
              "Itakura slope must be > 1, got " << itakura_slope);
}

std::int64_t DtwWindow::NumCells() const {
  std::int64_t n = 0;
  for (int i = 0; i < rows; ++i) n += last[i] - first[i] + 1;
  return n;
}

DtwWindow FullDtwWindow(int rows, int cols) {
  MOCAP_CHECK(rows > 0 && cols > 0, "empty cost matrix (" << rows << " x " << cols << ")");
  DtwWindow w;
  w.rows = rows;
  w.cols = cols;
  w.first.assign(rows, 0);
  w.last.assign(rows, cols - 1);
  return w;
}

namespace {

constexpr double kRoundingSlack =
    1e-9;  // Cells on the band's edge up to rounding of i (N-1)/(M-1) are inside.

bool Connects(const DtwWindow& w) {
  if (w.first[0] != 0 || w.last[w.rows - 1] != w.cols - 1) return false;
  for (int i = 0; i < w.rows; ++i) {
    if (w.first[i] > w.last[i]) return false;
    if (i > 0 && w.first[i] > w.last[i - 1] + 1) return false;
  }
  return true;
}

DtwWindow SakoeChibaWindow(int rows, int cols, double radius) {
  DtwWindow w = FullDtwWindow(rows, cols);
  const double slope = rows > 1 ? static_cast<double>(cols - 1) / (rows - 1) : 0;
  for (int i = 0; i < rows; ++i) {
    const double centre = i * slope;
    w.first[i] = std::max(0, static_cast<int>(std::ceil(centre - radius - kRoundingSlack)));
    w.last[i] = std::min(cols - 1, static_cast<int>(std::floor(centre + radius + kRoundingSlack)));
  }
  return w;
}

DtwWindow ItakuraWindow(int rows, int cols, double s) {
  DtwWindow w = FullDtwWindow(rows, cols);
  if (rows == 1 && cols == 1) return w;
  MOCAP_CHECK(rows > 1 && cols > 1, "an Itakura parallelogram cannot connect the corners of a "
                                        << rows << " x " << cols << " matrix");
  const double aspect = static_cast<double>(cols - 1) / (rows - 1);
  MOCAP_CHECK(aspect <= s && aspect >= 1 / s, "an Itakura parallelogram of slope "
                                                  << s << " cannot connect the corners of a " << rows << " x "
                                                  << cols << " matrix (aspect " << aspect
                                                  << " outside [1/s, s])");
  for (int i = 0; i < rows; ++i) {
    const double x = static_cast<double>(i) / (rows - 1);
    const double y_lo = std::max(x / s, 1 - s * (1 - x)), y_hi = std::min(s * x, 1 - (1 - x) / s);
    w.first[i] = std::clamp(static_cast<int>(std::ceil(y_lo * (cols - 1) - kRoundingSlack)), 0, cols - 1);
    w.last[i] = std::clamp(static_cast<int>(std::floor(y_hi * (cols - 1) + kRoundingSlack)), 0, cols - 1);
    if (w.first[i] > w.last[i]) w.first[i] = w.last[i] = static_cast<int>(std::lround(x * (cols - 1)));
  }
  // Rounding to whole cells can leave consecutive rows apart: widen the lower row to the right until they
  // touch, and keep both edges monotone.
  for (int i = 1; i < rows; ++i) {
    w.last[i] = std::max(w.last[i], w.last[i - 1]);
    if (w.first[i] > w.last[i - 1] + 1) w.last[i - 1] = w.first[i] - 1;
  }
  for (int i = rows - 2; i >= 0; --i) w.first[i] = std::min(w.first[i], w.first[i + 1]);
  w.first[0] = 0;
  w.last[rows - 1] = cols - 1;
  for (int i = 1; i < rows; ++i) w.last[i] = std::max(w.last[i], w.last[i - 1]);
  return w;
}

constexpr char kNonFinite[] = "the cost matrix has non-finite entries (NaN or infinity in a motion?)";

void CheckNotEmpty(const CostMatrix& cost) {
  MOCAP_CHECK(cost.rows() > 0 && cost.cols() > 0,
              "empty cost matrix (" << cost.rows() << " x " << cost.cols() << ")");
}

// The DTW driver over any row source: row_of(i) returns a pointer p with p[j] = cost(i, j) on row i's range.
template <typename RowOf>
DtwResult WindowedDtw(const DtwWindow& window, RowOf row_of, const DtwStepWeights& w) {
  w.Check();
  std::vector<std::int64_t> offset(window.rows + 1, 0);
  for (int i = 0; i < window.rows; ++i)
    offset[i + 1] = offset[i] + internal::DirBytes(window.last[i] - window.first[i] + 1);
  // Every byte is written by the kernel before the backtrack reads it: no need to clear them first.
  const auto dirs = std::make_unique_for_overwrite<std::uint8_t[]>(offset.back());
  internal::DtwRowRing ring(window.cols);
  internal::DtwFirstRow(row_of(0), ring.Last(), 0, window.last[0], w, row_of(0)[0], dirs.get());
  const bool finite =
      internal::AllFinite(row_of(0), 0, window.last[0]) &
      internal::DtwRows(
          1, window.rows, [&](int i) { return window.first[i]; }, [&](int i) { return window.last[i]; },
          row_of, [&](int i) { return dirs.get() + offset[i]; }, w, ring);
  MOCAP_CHECK(finite, kNonFinite);
  const double* cur = ring.Last();
  DtwResult result;
  result.total_cost = cur[window.cols];
  result.path = internal::Backtrack(window.rows - 1, window.cols - 1, [&](int i, int j) {
    return internal::DirOfCell(dirs.get() + offset[i], window.first[i], j);
  });
  result.cost_per_path_cell = result.total_cost / static_cast<double>(result.path.size());
  result.cost_per_frame_sum = result.total_cost / (window.rows + window.cols);
  return result;
}

}  // namespace

DtwWindow MakeDtwWindow(int rows, int cols, const DtwOptions& options) {
  options.Check();
  MOCAP_CHECK(rows > 0 && cols > 0, "empty cost matrix (" << rows << " x " << cols << ")");
  switch (options.constraint) {
    case DtwConstraint::kNone:
      return FullDtwWindow(rows, cols);
    case DtwConstraint::kItakuraParallelogram:
      return ItakuraWindow(rows, cols, options.itakura_slope);
    case DtwConstraint::kSakoeChibaBand:
      break;
  }
  DtwWindow w = SakoeChibaWindow(rows, cols, options.band_radius);
  if (Connects(w)) return w;
  int needed = static_cast<int>(std::ceil(options.band_radius));
  while (!Connects(SakoeChibaWindow(rows, cols, needed))) ++needed;
  MOCAP_CHECK(false, "a Sakoe-Chiba band of radius "
                         << options.band_radius << " cannot connect (0, 0) to (" << rows - 1 << ", "
                         << cols - 1 << ") for a " << rows << " x " << cols
                         << " cost matrix; the smallest radius that does is " << needed);
  return w;
}

DtwResult Dtw(const CostMatrix& cost, const DtwOptions& options) {
  CheckNotEmpty(cost);
  const DtwWindow window =
      MakeDtwWindow(static_cast<int>(cost.rows()), static_cast<int>(cost.cols()), options);
  return WindowedDtw(
      window, [&](int i) { return cost.row(i).data(); }, options.step_weights);
}

DtwResult DtwInWindow(const DtwWindow& window, const std::vector<double>& banded_costs,
                      const DtwStepWeights& step_weights) {
  MOCAP_CHECK(
      static_cast<std::int64_t>(banded_costs.size()) == window.NumCells(),
      "banded costs: " << banded_costs.size() << " values for " << window.NumCells() << " window cells");
  MOCAP_CHECK(Connects(window), "the window does not connect the corners");
  std::vector<std::int64_t> offset(window.rows, 0);
  for (int i = 1; i < window.rows; ++i)
    offset[i] = offset[i - 1] + (window.last[i - 1] - window.first[i - 1] + 1);
  return WindowedDtw(
      window, [&](int i) { return banded_costs.data() + offset[i] - window.first[i]; }, step_weights);
}

DtwDistanceResult DtwDistance(const CostMatrix& cost, const DtwOptions& options) {
  CheckNotEmpty(cost);
  const DtwWindow window =
      MakeDtwWindow(static_cast<int>(cost.rows()), static_cast<int>(cost.cols()), options);
  const DtwStepWeights& w = options.step_weights;
  internal::DtwRowRing ring(window.cols);
  internal::DtwFirstRow(cost.row(0).data(), ring.Last(), 0, window.last[0], w, cost(0, 0), nullptr);
  const bool finite = internal::AllFinite(cost.row(0).data(), 0, window.last[0]) &
                      internal::DtwRows(
                          1, window.rows, [&](int i) { return window.first[i]; },
                          [&](int i) { return window.last[i]; }, [&](int i) { return cost.row(i).data(); },
                          [](int) { return static_cast<std::uint8_t*>(nullptr); }, w, ring);
  MOCAP_CHECK(finite, kNonFinite);
  const double* cur = ring.Last();
  DtwDistanceResult result;
  result.total_cost = cur[window.cols];
  result.cost_per_frame_sum = result.total_cost / (window.rows + window.cols);
  return result;
}

bool IsWarpingPath(const DtwPath& path, int rows, int cols) {
  if (path.empty() || !(path.front() == PathCell{0, 0}) || !(path.back() == PathCell{rows - 1, cols - 1})) {
    return false;
  }
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int da = path[k].a - path[k - 1].a, db = path[k].b - path[k - 1].b;
    if (da < 0 || db < 0 || da > 1 || db > 1 || da + db == 0) return false;
  }
  return true;
}

double PathCost(const CostMatrix& cost, const DtwPath& path, const DtwStepWeights& w) {
  MOCAP_CHECK(!path.empty(), "empty path");
  double total = cost(path[0].a, path[0].b);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int da = path[k].a - path[k - 1].a, db = path[k].b - path[k - 1].b;
    const double weight = da && db ? w.diagonal : da ? w.vertical : w.horizontal;
    total += weight * cost(path[k].a, path[k].b);
  }
  return total;
}

}  // namespace mocap
