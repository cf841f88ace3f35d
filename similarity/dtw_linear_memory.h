// similarity/dtw_linear_memory.h — the exact DTW path without the M x N matrices: divide and conquer in
// linear memory (Hirschberg 1975, applied to DTW).
//
// Method. To find the optimal path from (i0, j0) to (i1, j1): a forward pass over rows i0..mid gives the best
// cost F(mid, j) of reaching each cell of row mid; a backward pass over rows i1..mid+1 gives the best cost
// B(mid+1, j') of finishing from each cell of row mid+1 (not counting that cell). The optimal path leaves row
// mid at the step (mid, j) -> (mid+1, j'), j' in {j, j+1}, minimising F + w(step) c(mid+1, j') + B; the two
// halves are solved recursively. Small subproblems (at most base_case_cells) are solved with the full DTW and
// its backtrack. Costs come from a LocalCost by blocks of rows, so the cost matrix is never stored: memory is
// O(M + N + base_case_cells). Each level evaluates the costs of its subproblems once (forward or backward
// half) and the areas about halve from level to level, so every cell's cost is evaluated about twice in
// total: the price of linear memory is mostly those extra cost evaluations.
//
// Memory budget. The base case streams its costs by chunks of rows and keeps two bits per cell for the
// backtrack, so a base case of C cells needs C / 4 bytes. LinearMemoryDtwOptionsForBudget() picks the
// largest base case a budget allows: when the whole M x N box fits (M N / 4 bytes: 1.3 GB for two 72,000-frame
// takes) every cost is computed once and there is no division at all; each halving of the budget below that
// adds one level and about half a pass of cost evaluations.
//
// Exactness: the path is optimal and its cost equals Dtw()'s. When the optimal path is unique it is Dtw()'s
// path; with ties (equal-cost alternatives), both pick an optimal path and the rule at a split (larger j'
// first, then the diagonal step) approximates the backtrack's tie-break, so the paths may differ while their
// costs agree.
#pragma once

#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"

namespace mocap {

struct LinearMemoryDtwOptions {
  std::int64_t base_case_cells = 1 << 16;  // Subproblems up to this bounding-box size use the full DTW.
  int chunk_rows = 128;                    // Rows of costs requested from the LocalCost at a time.
  // A chunk's costs on all cores (TBB, blocks of 32 rows), computed while the previous chunk is swept.
  bool parallel = true;
  // When set, called with every block of costs the first level computes: rows [i0, i1) x columns [j0, j1),
  // block(i - i0, j - j0) at block[(i - i0) * stride + (j - j0)]. Together the blocks cover each cell of
  // every row's window range exactly once (and possibly cells beside a band), so a figure can be pooled from
  // them (similarity/cost_pooling.h) without a second pass. Called by one thread at a time, not always the
  // caller's (the next chunk's costs are computed while the current one is swept).
  std::function<void(int i0, int i1, int j0, int j1, const double* block, Eigen::Index stride)>
      observe_first_pass;
};

// The memory DtwLinearMemory() takes for an M x N problem besides the LocalCost's own (bytes): rows of
// accumulated costs, three chunks of costs, the path, and the largest base case's directions.
std::int64_t LinearMemoryDtwBytes(int rows, int cols, const LinearMemoryDtwOptions& options);
// options with base_case_cells as large as budget_bytes allows (at least the default). Throws
// std::invalid_argument when even the default base case does not fit (LinearMemoryDtwBytes says how much
// is needed).
LinearMemoryDtwOptions LinearMemoryDtwOptionsForBudget(int rows, int cols, std::int64_t budget_bytes,
                                                       LinearMemoryDtwOptions options = {});

struct LinearMemoryDtwSummary {
  std::int64_t cost_cells_evaluated = 0;  // Sum of block areas requested from the LocalCost.
  int max_depth = 0;
};

// Same result as Dtw(full matrix, options) (see above); options.constraint is honoured.
DtwResult DtwLinearMemory(const LocalCost& cost, const DtwOptions& options = {},
                          const LinearMemoryDtwOptions& linear_options = {},
                          LinearMemoryDtwSummary* summary = nullptr);

}  // namespace mocap
