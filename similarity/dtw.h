// similarity/dtw.h — dynamic time warping over a cost matrix (Sakoe & Chiba 1978; Mueller, "Information
// Retrieval for Music and Motion", ch. 4).
//
// A warping path p = (p_0, ..., p_L-1), p_k = (a_k, b_k), runs from (0, 0) to (M-1, N-1) (boundary condition)
// by the steps (1, 0) "vertical" (next frame of A, same frame of B), (0, 1) "horizontal" and (1, 1)
// "diagonal" (monotone and continuous). Its cost is
//   c(p_0) + sum_{k>=1} w(step_k) c(p_k),
// with step weights w (default 1, 1, 1; the symmetric pattern of Sakoe & Chiba uses diagonal weight 2). DTW
// finds a path of least cost by the recursion D(i, j) = min(D(i-1, j-1) + w_d c, D(i-1, j) + w_v c, D(i, j-1)
// + w_h c). Tie-break, documented because paths are compared exactly: when several predecessors are equally
// good the diagonal wins, then the vertical step, then the horizontal one (at the recursion and hence in the
// backtrack).
//
// Global constraints restrict the cells a path may use (a "window", one column range per row):
// - Sakoe-Chiba band of radius r (in frames of B): cells with |j - i (N-1)/(M-1)| <= r, i.e. around the
//   straight line from corner to corner, slanted to the aspect ratio. A steep line needs a wide enough band
//   for consecutive rows to touch; when the band cannot connect (0, 0) to (M-1, N-1), MakeDtwWindow throws
//   std::invalid_argument naming the smallest radius that would.
// - Itakura parallelogram with slope s > 1: cells whose normalised position (x, y) = (i/(M-1), j/(N-1)) lies
//   between the lines of slope s and 1/s through both corners. Requires 1/s <= (N-1)/(M-1) <= s (else it
//   throws); rows are widened where rounding to whole cells would disconnect them.
//
// Normalised costs: total / path length, and total / (M + N) (the latter needs no path, so DtwDistance offers
// it).
#pragma once

#include <cstdint>
#include <vector>

#include "similarity/cost_matrix.h"

namespace mocap {

struct DtwStepWeights {
  double vertical = 1;    // Step (1, 0).
  double horizontal = 1;  // Step (0, 1).
  double diagonal = 1;    // Step (1, 1).
  void Check() const;     // Finite and non-negative.
};

enum class DtwConstraint { kNone, kSakoeChibaBand, kItakuraParallelogram };

struct DtwOptions {
  DtwStepWeights step_weights;
  DtwConstraint constraint = DtwConstraint::kNone;
  double band_radius = 10;   // Sakoe-Chiba radius, frames of B.
  double itakura_slope = 2;  // Itakura maximum slope (> 1).
  void Check() const;
};

// The cells a path may use: row i may use columns [first[i], last[i]]. Both are non-decreasing in i.
struct DtwWindow {
  int rows = 0, cols = 0;
  std::vector<int> first, last;
  std::int64_t NumCells() const;
  bool Contains(int i, int j) const { return j >= first[i] && j <= last[i]; }
};

DtwWindow FullDtwWindow(int rows, int cols);
// The window of the options' constraint for an M x N matrix. Throws std::invalid_argument when it cannot
// connect the corners (see above).
DtwWindow MakeDtwWindow(int rows, int cols, const DtwOptions& options);

struct PathCell {
  int a = 0, b = 0;
  bool operator==(const PathCell&) const = default;
};
using DtwPath = std::vector<PathCell>;

struct DtwResult {
  double total_cost = 0;
  double cost_per_path_cell = 0;  // total / path length.
  double cost_per_frame_sum = 0;  // total / (M + N).
  DtwPath path;                   // From (0, 0) to (M-1, N-1).
};

// Full DTW: the accumulated costs in a few rows and two bits per window cell for the backtrack (M N / 4 bytes
// without a constraint). Throws std::invalid_argument on an empty matrix, bad options, or a non-finite cost
// inside the window (cells outside it are never read, so they are not checked: a band does less work).
//
// Speed (docs/BENCHMARKS.md): rows are swept four at a time so that four cells of an anti-diagonal are in
// flight, and the directions are recomputed afterwards four cells per vector (similarity/dtw_kernel.h); costs
// and paths are bit-identical to the textbook recursion with the tie-break above.
DtwResult Dtw(const CostMatrix& cost, const DtwOptions& options = {});
// DTW on a window with costs stored per window cell: row i's cells at banded_costs[offset_i + (j -
// first[i])], the rows one after another (offset_0 = 0). For the multiscale refinement.
DtwResult DtwInWindow(const DtwWindow& window, const std::vector<double>& banded_costs,
                      const DtwStepWeights& step_weights);

// Distance only, a few rows of memory: total cost and total / (M + N); path length is not tracked. Same
// checks as Dtw().
struct DtwDistanceResult {
  double total_cost = 0;
  double cost_per_frame_sum = 0;
};
DtwDistanceResult DtwDistance(const CostMatrix& cost, const DtwOptions& options = {});

// True when the path is anchored at (0, 0) and (rows-1, cols-1) and every step is (1,0), (0,1) or (1,1).
bool IsWarpingPath(const DtwPath& path, int rows, int cols);
// The cost of a path by the definition above.
double PathCost(const CostMatrix& cost, const DtwPath& path, const DtwStepWeights& step_weights);

}  // namespace mocap
