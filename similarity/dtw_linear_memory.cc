#include "similarity/dtw_linear_memory.h"

#include <algorithm>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "similarity/dtw_kernel.h"

namespace mocap {

using internal::kInfinity;

namespace {

class DivideAndConquer {
 public:
  DivideAndConquer(const LocalCost& cost, const DtwWindow& window, const DtwStepWeights& w,
                   const LinearMemoryDtwOptions& options, LinearMemoryDtwSummary& summary)
      : cost_(cost),
        window_(window),
        w_(w),
        options_(options),
        summary_(summary),
        ring_(window.cols),
        forward_(window.cols + 1),
        next_b_(window.cols + 1),
        next_c_(window.cols + 1),
        row_b_(window.cols + 1),
        row_c_(window.cols + 1) {}

  // Appends the path from (i0, j0) to (i1, j1), with each cell's cost, to path_ and costs_.
  void Solve(int i0, int j0, int i1, int j1, int depth) {
    summary_.max_depth = std::max(summary_.max_depth, depth);
    // The first level's passes (the two halves, or the base case) compute every cell of the window's rows
    // once: the observer sees them.
    observing_ = depth == 0 && static_cast<bool>(options_.observe_first_pass);
    const std::int64_t box = static_cast<std::int64_t>(i1 - i0 + 1) * (j1 - j0 + 1);
    if (i1 - i0 <= 1 || box <= options_.base_case_cells) {
      BaseCase(i0, j0, i1, j1);
      observing_ = false;
      return;
    }
    const int mid = (i0 + i1) / 2;
    // F(mid, .): left in ring_.Last(), kept in forward_ (the unit-weight backward pass reuses the ring).
    Forward(i0, j0, mid, j1);
    {
      const double* f = ring_.Last();
      std::copy(f + Lo(mid, j0), f + Hi(mid, j1) + 2, forward_.begin() + Lo(mid, j0));
    }
    if (internal::HasUnitWeights(w_)) {  // row_b_: B(mid + 1, .), row_c_: c(mid + 1, .).
      BackwardUnitWeights(mid + 1, j0, i1, j1);
    } else {
      Backward(mid + 1, j0, i1, j1);
    }
    const int lo = Lo(mid, j0), hi = Hi(mid, j1), lo1 = Lo(mid + 1, j0), hi1 = Hi(mid + 1, j1);
    const double* forward = forward_.data();
    double best = kInfinity;
    int best_j = -1, best_j1 = -1;
    // Larger j' first, the diagonal before the vertical step: strict improvement keeps the first on ties.
    for (int jn = hi1; jn >= lo1; --jn) {
      const double finish = row_c_[jn];
      if (jn - 1 >= lo && jn - 1 <= hi) {
        const double total =
            forward[jn] + w_.diagonal * finish + row_b_[jn];  // forward[jn] = F(mid, jn - 1).
        if (total < best) best = total, best_j = jn - 1, best_j1 = jn;
      }
      if (jn >= lo && jn <= hi) {
        const double total = forward[jn + 1] + w_.vertical * finish + row_b_[jn];
        if (total < best) best = total, best_j = jn, best_j1 = jn;
      }
    }
    MOCAP_CHECK(best_j >= 0, "linear-memory DTW: no path crosses row " << mid << " (window not connected?)");
    observing_ = false;
    Solve(i0, j0, mid, best_j, depth + 1);
    Solve(mid + 1, best_j1, i1, j1, depth + 1);
  }

  std::vector<PathCell> path_;
  std::vector<double> costs_;

 private:
  int Lo(int i, int j0) const { return std::max(window_.first[i], j0); }
  int Hi(int i, int j1) const { return std::min(window_.last[i], j1); }

  // Costs of rows [r0, r1) over columns [c0, c1] of the LocalCost, and where they are.
  struct Chunk {
    std::vector<double> data;
    int r0 = 0, c0 = 0;
    Eigen::Index width = 0;
    // Row i's costs, indexed by absolute column.
    const double* Row(int i) const { return data.data() + static_cast<std::ptrdiff_t>(i - r0) * width - c0; }
  };

  // Computes rows [r0, r1) over columns [c0, c1] into `chunk`. With options_.parallel, in blocks of
  // kParallelBlockRows on all cores (four blocks per default chunk, so that a thread that finishes its sweep
  // early can take one; d^p pays its window of 2 rho rows per block). Counts the cells and shows them to the
  // observer; called by one thread at a time.
  void FetchInto(Chunk& chunk, int r0, int r1, int c0, int c1) {
    constexpr int kParallelBlockRows = 32;
    chunk.r0 = r0;
    chunk.c0 = c0;
    chunk.width = c1 - c0 + 1;
    chunk.data.resize(static_cast<std::size_t>(r1 - r0) * chunk.width);
    const int blocks = (r1 - r0 + kParallelBlockRows - 1) / kParallelBlockRows;
    auto block = [&](int b) {
      const int b0 = r0 + b * kParallelBlockRows, b1 = std::min(r1, b0 + kParallelBlockRows);
      cost_.Block(b0, b1, c0, c1 + 1, chunk.data.data() + static_cast<std::ptrdiff_t>(b0 - r0) * chunk.width,
                  chunk.width);
    };
    if (options_.parallel && blocks > 1) {
      ParallelFor(0, blocks, block);
    } else {
      for (int b = 0; b < blocks; ++b) block(b);
    }
    summary_.cost_cells_evaluated += static_cast<std::int64_t>(r1 - r0) * chunk.width;
    if (observing_) options_.observe_first_pass(r0, r1, c0, c1 + 1, chunk.data.data(), chunk.width);
  }
  void Fetch(int r0, int r1, int c0, int c1) {
    FetchInto(chunk_, r0, r1, c0, c1);
    chunk_r0_ = chunk_.r0;
  }
  const double* Row(int i) const { return chunk_.Row(i); }

  // Rows i0..i1 over the box's columns [j0, j1], chunk by chunk: sweep(r, r1) runs on rows [r, r1) (read
  // through Row()) while, with options_.parallel, the next chunk's costs are computed on the other cores; a
  // thread that finishes its sweep first joins that computation (TBB's wait steals its blocks).
  template <typename Sweep>
  void StreamRows(int i0, int j0, int i1, int j1, Sweep&& sweep) {
    auto end_of = [&](int r) { return std::min(i1 + 1, r + options_.chunk_rows); };
    Fetch(i0, end_of(i0), Lo(i0, j0), Hi(end_of(i0) - 1, j1));
    for (int r = i0; r <= i1; r = end_of(r)) {
      const int r1 = end_of(r);
      const bool more = r1 <= i1;
      auto fetch_next = [&] { FetchInto(next_, r1, end_of(r1), Lo(r1, j0), Hi(end_of(r1) - 1, j1)); };
      if (more && options_.parallel) {
        RunConcurrently(fetch_next, [&] { sweep(r, r1); });
      } else {
        sweep(r, r1);
        if (more) fetch_next();
      }
      if (more) {
        std::swap(chunk_, next_);
        chunk_r0_ = chunk_.r0;
      }
    }
  }

  // Row pointer for any row, fetching chunks backward (rows descending).
  const double* RowDescending(int i, int i_first, int j0, int j1) {
    if (chunk_.data.empty() || i < chunk_r0_ || i >= chunk_r0_ + chunk_rows_) {
      const int r0 = std::max(i_first, i - options_.chunk_rows + 1);
      Fetch(r0, i + 1, Lo(r0, j0), Hi(i, j1));
      chunk_rows_ = i + 1 - r0;
    }
    return Row(i);
  }
  void ResetChunk() { chunk_.data.clear(); }

  // F over rows i0..i1 from (i0, j0); leaves row i1 as ring_.Last() (shifted layout). Costs by chunks of
  // rows, each swept in strips (dtw_kernel.h).
  void Forward(int i0, int j0, int i1, int j1) {
    StreamRows(i0, j0, i1, j1, [&](int r, int r1) {
      if (r == i0) internal::DtwFirstRow(Row(i0), ring_.Last(), j0, Hi(i0, j1), w_, 0.0, nullptr);
      internal::DtwRows(
          r == i0 ? i0 + 1 : r, r1, [&](int i) { return Lo(i, j0); }, [&](int i) { return Hi(i, j1); },
          [&](int i) { return Row(i); }, [](int) { return static_cast<std::uint8_t*>(nullptr); }, w_, ring_);
    });
  }

  // Backward() for unit step weights, in strips: with G(i, j) = c(i, j) + B(i, j) the cost-to-go recursion
  // B(i, j) = min(G(i+1, j), G(i+1, j+1), G(i, j+1)) becomes G = c + min(G of the three successors), the
  // forward recursion on the matrix reversed in both axes, so the forward strip kernel computes it. G is
  // rounded exactly as Backward() rounds c + B, so row_b_ (the min over G of the successors) is bit-identical
  // to Backward()'s and so is the split.
  void BackwardUnitWeights(int i0, int j0, int i1, int j1) {
    // Reversed coordinates: row r = i1 - i, column k = j1 - j; reversed_[r - chunk start] holds row i's
    // costs.
    auto lo_of = [&](int r) { return j1 - Hi(i1 - r, j1); };
    auto hi_of = [&](int r) { return j1 - Lo(i1 - r, j0); };
    const int rows = i1 - i0 + 1;
    for (int r = 0; r < rows; r += options_.chunk_rows) {
      const int r1 = std::min(rows, r + options_.chunk_rows);
      // Rows i1 - r down to i1 - r1 + 1, fetched in one block and reversed into reversed_.
      const int top = i1 - r1 + 1, bottom = i1 - r;
      Fetch(top, bottom + 1, Lo(top, j0), Hi(bottom, j1));
      const int width = j1 - j0 + 1;
      reversed_.resize(static_cast<std::size_t>(r1 - r) * width);
      for (int rr = r; rr < r1; ++rr) {
        const double* c = Row(i1 - rr);
        double* out = reversed_.data() + static_cast<std::size_t>(rr - r) * width;
        for (int k = lo_of(rr); k <= hi_of(rr); ++k) out[k] = c[j1 - k];
      }
      auto cost_of = [&](int rr) { return reversed_.data() + static_cast<std::size_t>(rr - r) * width; };
      if (r == 0) internal::DtwFirstRow(cost_of(0), ring_.Last(), 0, hi_of(0), w_, cost_of(0)[0], nullptr);
      internal::DtwRows(
          r == 0 ? 1 : r, r1, lo_of, hi_of, cost_of, [](int) { return static_cast<std::uint8_t*>(nullptr); },
          w_, ring_);
      if (r1 == rows) {  // Row i0's costs, for the split.
        const double* c = Row(i0);
        for (int j = Lo(i0, j0); j <= Hi(i0, j1); ++j) row_c_[j] = c[j];
      }
    }
    // B(i0, j) from G of rows i0 (ring's last) and i0 + 1 (the one before), +inf where a successor is
    // outside.
    const double* g0 = ring_.Last();
    const double* g1 = rows > 1 ? ring_.Previous(1) : nullptr;
    auto g = [&](const double* row, int i, int j) {
      return j >= Lo(i, j0) && j <= Hi(i, j1) ? row[j1 - j + 1] : kInfinity;
    };
    for (int j = Lo(i0, j0); j <= Hi(i0, j1); ++j) {
      double best = i0 == i1 && j == j1 ? 0 : kInfinity;
      if (g1) best = std::min({best, g(g1, i0 + 1, j), g(g1, i0 + 1, j + 1)});
      if (j < Hi(i0, j1)) best = std::min(best, g(g0, i0, j + 1));
      row_b_[j] = best;
    }
  }

  // B(i, j) = best cost after (i, j) to (i1, j1), over rows i1 down to i0; leaves row i0's B in row_b_ and
  // its costs in row_c_ (absolute columns, +inf outside the row's range).
  void Backward(int i0, int j0, int i1, int j1) {
    ResetChunk();
    // Row i1: horizontal steps only.
    {
      const double* c = RowDescending(i1, i0, j0, j1);
      const int lo = Lo(i1, j0);
      std::fill(row_b_.begin(), row_b_.end(), kInfinity);
      std::fill(row_c_.begin(), row_c_.end(), kInfinity);
      row_b_[j1] = 0;
      row_c_[j1] = c[j1];
      for (int j = j1 - 1; j >= lo; --j) {
        row_c_[j] = c[j];
        row_b_[j] = w_.horizontal * c[j + 1] + row_b_[j + 1];
      }
    }
    for (int i = i1 - 1; i >= i0; --i) {
      std::swap(next_b_, row_b_);
      std::swap(next_c_, row_c_);
      const double* c = RowDescending(i, i0, j0, j1);
      const int lo = Lo(i, j0), hi = Hi(i, j1), next_lo = Lo(i + 1, j0), next_hi = Hi(i + 1, j1);
      // Clear what the older row left in row_b_/row_c_ and bound the next row's range with +inf.
      std::fill(row_b_.begin() + lo, row_b_.begin() + std::max(hi, next_hi) + 1, kInfinity);
      std::fill(row_c_.begin() + lo, row_c_.begin() + std::max(hi, next_hi) + 1, kInfinity);
      double right_b = kInfinity, right_c = kInfinity;  // B and c of (i, j + 1).
      for (int j = hi; j >= lo; --j) {
        const bool down = j >= next_lo && j <= next_hi, diag = j + 1 >= next_lo && j + 1 <= next_hi;
        double best = down ? w_.vertical * next_c_[j] + next_b_[j] : kInfinity;
        if (diag) best = std::min(best, w_.diagonal * next_c_[j + 1] + next_b_[j + 1]);
        if (j < hi) best = std::min(best, w_.horizontal * right_c + right_b);
        row_b_[j] = best;
        row_c_[j] = c[j];
        right_b = best;
        right_c = c[j];
      }
    }
  }

  // Full DTW over the box with costs streamed by chunks of rows: two bits per cell for the backtrack, no
  // cost matrix. The path's costs are fetched again afterwards, row by row over the columns it takes.
  void BaseCase(int i0, int j0, int i1, int j1) {
    const int rows = i1 - i0 + 1, width = j1 - j0 + 1;
    // Two bits per cell (dtw_kernel.h), rows at a fixed stride, row i's first byte holding column Lo(i, j0).
    const std::size_t stride = internal::DirBytes(width);
    dirs_.resize(static_cast<std::size_t>(rows) * stride);
    auto dir_row = [&](int i) { return dirs_.data() + static_cast<std::size_t>(i - i0) * stride; };
    StreamRows(i0, j0, i1, j1, [&](int r, int r1) {
      if (r == i0) internal::DtwFirstRow(Row(i0), ring_.Last(), j0, Hi(i0, j1), w_, 0.0, dir_row(i0));
      internal::DtwRows(
          r == i0 ? i0 + 1 : r, r1, [&](int i) { return Lo(i, j0); }, [&](int i) { return Hi(i, j1); },
          [&](int i) { return Row(i); }, dir_row, w_, ring_);
    });
    observing_ = false;
    const DtwPath sub = internal::Backtrack(
        i1, j1, [&](int i, int j) { return internal::DirOfCell(dir_row(i), Lo(i, j0), j); });
    MOCAP_CHECK(sub.front() == (PathCell{i0, j0}), "linear-memory DTW: base case did not reach its start");
    for (std::size_t k = 0; k < sub.size();) {  // Row by row, the columns the path takes in that row.
      const int r = sub[k].a;
      std::size_t end = k;
      while (end < sub.size() && sub[end].a == r) ++end;
      Fetch(r, r + 1, sub[k].b, sub[end - 1].b);
      for (; k < end; ++k) {
        path_.push_back(sub[k]);
        costs_.push_back(Row(sub[k].a)[sub[k].b]);
      }
    }
  }

  const LocalCost& cost_;
  const DtwWindow& window_;
  DtwStepWeights w_;
  LinearMemoryDtwOptions options_;
  LinearMemoryDtwSummary& summary_;
  internal::DtwRowRing ring_;
  std::vector<double> forward_;
  std::vector<double> next_b_, next_c_, row_b_, row_c_;
  Chunk chunk_, next_;
  std::vector<double> reversed_;
  std::vector<std::uint8_t> dirs_;
  bool observing_ = false;
  int chunk_r0_ = 0, chunk_rows_ = 0;
};

}  // namespace

std::int64_t LinearMemoryDtwBytes(int rows, int cols, const LinearMemoryDtwOptions& options) {
  const std::int64_t m = rows, n = cols;
  const std::int64_t row_vectors = 10 * (n + 1) * 8;           // The ring (5 rows) and 5 rows of the split.
  const std::int64_t chunks = 3 * options.chunk_rows * n * 8;  // Costs, the next chunk's, a reversed copy.
  const std::int64_t path = (m + n) * (16 + 8);                // Cells and costs, with the base case's copy.
  const std::int64_t window = 2 * m * 4;
  const std::int64_t base = std::min(options.base_case_cells, m * n);
  const std::int64_t base_rows = std::min(m, base);  // Each row's directions round up to whole bytes.
  return row_vectors + chunks + path + window + internal::DirBytes(base) + base_rows;
}

LinearMemoryDtwOptions LinearMemoryDtwOptionsForBudget(int rows, int cols, std::int64_t budget_bytes,
                                                       LinearMemoryDtwOptions options) {
  const std::int64_t needed = LinearMemoryDtwBytes(rows, cols, options);
  MOCAP_CHECK(needed <= budget_bytes, "linear-memory DTW of " << rows << " x " << cols << " frames needs "
                                                              << needed << " bytes, the budget is "
                                                              << budget_bytes);
  // Four cells per spare byte (the byte per row that rounding may add is counted in `needed`).
  const std::int64_t cells = options.base_case_cells + 4 * (budget_bytes - needed);
  options.base_case_cells = std::min(cells, static_cast<std::int64_t>(rows) * cols);
  options.base_case_cells = std::max<std::int64_t>(options.base_case_cells, 4);
  return options;
}

DtwResult DtwLinearMemory(const LocalCost& cost, const DtwOptions& options,
                          const LinearMemoryDtwOptions& linear_options, LinearMemoryDtwSummary* summary) {
  MOCAP_CHECK(linear_options.base_case_cells >= 4 && linear_options.chunk_rows >= 1,
              "linear-memory DTW: base_case_cells must be >= 4 and chunk_rows >= 1");
  const DtwWindow window = MakeDtwWindow(cost.Rows(), cost.Cols(), options);
  LinearMemoryDtwSummary local_summary;
  DivideAndConquer solver(cost, window, options.step_weights, linear_options, local_summary);
  solver.Solve(0, 0, window.rows - 1, window.cols - 1, 0);
  for (double c : solver.costs_) {
    MOCAP_CHECK(std::isfinite(c), "the local costs have non-finite entries (NaN or infinity in a motion?)");
  }
  DtwResult result;
  result.path = std::move(solver.path_);
  const DtwStepWeights& w = options.step_weights;
  result.total_cost = solver.costs_[0];
  for (std::size_t k = 1; k < result.path.size(); ++k) {
    const int da = result.path[k].a - result.path[k - 1].a, db = result.path[k].b - result.path[k - 1].b;
    result.total_cost += (da && db ? w.diagonal : da ? w.vertical : w.horizontal) * solver.costs_[k];
  }
  result.cost_per_path_cell = result.total_cost / static_cast<double>(result.path.size());
  result.cost_per_frame_sum = result.total_cost / (window.rows + window.cols);
  if (summary) *summary = local_summary;
  return result;
}

}  // namespace mocap
