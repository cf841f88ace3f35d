#include "similarity/multiscale_dtw.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "similarity/warping.h"

namespace mocap {

void MultiscaleDtwOptions::Check() const {
  MOCAP_CHECK(coarsest_frames >= 2, "coarsest_frames must be >= 2, got " << coarsest_frames);
  MOCAP_CHECK(max_factor >= 1, "max_factor must be >= 1, got " << max_factor);
  MOCAP_CHECK(corridor_radius >= 0, "corridor_radius must be >= 0, got " << corridor_radius);
}

namespace {

CostOptions LevelOptions(const CostOptions& options, int factor) {
  CostOptions level = options;
  level.points.window_radius = (options.points.window_radius + factor - 1) / factor;
  return level;
}

// The fine window around a coarse path: 2 x 2 fine cells per coarse cell, widened by `radius`.
DtwWindow ProjectPath(const DtwPath& coarse, int rows, int cols, int radius) {
  DtwWindow w;
  w.rows = rows;
  w.cols = cols;
  std::vector<int> lo(rows, cols), hi(rows, -1);
  for (const PathCell& cell : coarse) {
    for (int i = 2 * cell.a; i <= std::min(2 * cell.a + 1, rows - 1); ++i) {
      lo[i] = std::min(lo[i], 2 * cell.b);
      hi[i] = std::max(hi[i], std::min(2 * cell.b + 1, cols - 1));
    }
  }
  w.first.resize(rows);
  w.last.resize(rows);
  for (int i = 0; i < rows; ++i) {
    const int i_lo = std::max(0, i - radius), i_hi = std::min(rows - 1, i + radius);
    // lo and hi are non-decreasing along a monotone path, so the extremes over the rows nearby are at the
    // ends.
    w.first[i] = std::max(0, lo[i_lo] - radius);
    w.last[i] = std::min(cols - 1, hi[i_hi] + radius);
  }
  return w;
}

}  // namespace

DtwResult MultiscaleDtw(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& cost_options,
                        const DtwStepWeights& step_weights, const MultiscaleDtwOptions& options,
                        MultiscaleDtwSummary* summary) {
  options.Check();
  cost_options.Check();
  MOCAP_CHECK(a.NumFrames() > 0 && b.NumFrames() > 0, "empty motion");
  std::vector<PoseFeatures> levels_a{a}, levels_b{b};
  while (std::max(levels_a.back().NumFrames(), levels_b.back().NumFrames()) > options.coarsest_frames &&
         std::min(levels_a.back().NumFrames(), levels_b.back().NumFrames()) >= 4 &&
         (2 << (levels_a.size() - 1)) <= options.max_factor) {
    levels_a.push_back(SubsampleFrames(levels_a.back(), 2));
    levels_b.push_back(SubsampleFrames(levels_b.back(), 2));
  }
  const int coarsest = static_cast<int>(levels_a.size()) - 1;
  MultiscaleDtwSummary local;
  local.levels = coarsest + 1;
  DtwOptions dtw_options;
  dtw_options.step_weights = step_weights;
  const CostMatrix coarse_cost =
      ComputeCostMatrix(levels_a[coarsest], levels_b[coarsest], LevelOptions(cost_options, 1 << coarsest));
  local.cells_evaluated += coarse_cost.size();
  DtwResult result = Dtw(coarse_cost, dtw_options);
  for (int level = coarsest - 1; level >= 0; --level) {
    const PoseFeatures& fa = levels_a[level];
    const PoseFeatures& fb = levels_b[level];
    const DtwWindow window =
        ProjectPath(result.path, fa.NumFrames(), fb.NumFrames(), options.corridor_radius);
    const std::unique_ptr<LocalCost> cost = MakeLocalCost(fa, fb, LevelOptions(cost_options, 1 << level));
    std::vector<std::int64_t> offset(window.rows + 1, 0);
    for (int i = 0; i < window.rows; ++i) offset[i + 1] = offset[i] + (window.last[i] - window.first[i] + 1);
    std::vector<double> banded(offset.back());
    constexpr int kChunkRows = 64;
    const int chunks = (window.rows + kChunkRows - 1) / kChunkRows;
    std::vector<std::int64_t> evaluated(chunks, 0);
    auto fill_chunk = [&](int chunk) {
      const int r0 = chunk * kChunkRows, r1 = std::min(window.rows, r0 + kChunkRows);
      const int c0 = window.first[r0], c1 = window.last[r1 - 1] + 1;
      std::vector<double> block(static_cast<std::size_t>(r1 - r0) * (c1 - c0));
      cost->Block(r0, r1, c0, c1, block.data(), c1 - c0);
      evaluated[chunk] = static_cast<std::int64_t>(block.size());
      for (int i = r0; i < r1; ++i) {
        const double* row = block.data() + static_cast<std::size_t>(i - r0) * (c1 - c0) - c0;
        std::copy(row + window.first[i], row + window.last[i] + 1, banded.begin() + offset[i]);
      }
    };
    if (cost_options.parallel) {
      ParallelFor(0, chunks, fill_chunk);
    } else {
      for (int chunk = 0; chunk < chunks; ++chunk) fill_chunk(chunk);
    }
    for (std::int64_t e : evaluated) local.cells_evaluated += e;
    for (double c : banded) MOCAP_CHECK(std::isfinite(c), "the local costs have non-finite entries");
    result = DtwInWindow(window, banded, step_weights);
  }
  if (summary) *summary = local;
  return result;
}

PathDeviation ComparePaths(const DtwPath& exact, const DtwPath& approximate, int rows) {
  const std::vector<double> e = WarpFunction(exact, rows), x = WarpFunction(approximate, rows);
  PathDeviation d;
  for (int i = 0; i < rows; ++i) {
    const double diff = std::abs(e[i] - x[i]);
    d.mean_abs_frames += diff / rows;
    d.max_abs_frames = std::max(d.max_abs_frames, diff);
  }
  return d;
}

}  // namespace mocap
