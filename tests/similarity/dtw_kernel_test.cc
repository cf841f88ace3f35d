// The strip kernel of similarity/dtw_kernel.h (four rows per sweep, directions recomputed four cells per
// vector, two bits per cell) against the plain textbook DTW, through every entry point that uses it: Dtw,
// DtwDistance, DtwInWindow, SubsequenceDtw and DtwLinearMemory.
#include "similarity/dtw_kernel.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "similarity/dtw.h"
#include "similarity/dtw_linear_memory.h"
#include "similarity/subsequence_dtw.h"
#include "tests/similarity/dtw_reference.h"

namespace mocap {
namespace {

// Small integers as costs: many equal-cost alternatives, so the tie-break decides most cells, and every sum
// (and weighted sum with the weights below) is exact, so costs must agree exactly, not just closely.
CostMatrix TiedCostMatrix(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 2);
  CostMatrix c(rows, cols);
  for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = u(rng);
  return c;
}

// Sizes around the strip height (4) and the vector width (4): remainders of rows and columns, 1 x N, N x 1.
const std::vector<std::pair<int, int>> kSizes = {{1, 1}, {1, 13}, {13, 1}, {2, 2},  {3, 7},   {5, 5},
                                                 {6, 9}, {9, 6},  {17, 4}, {4, 17}, {37, 23}, {64, 50}};
const std::vector<DtwStepWeights> kWeights = {{1, 1, 1}, {1, 1, 2}, {1.5, 0.5, 1}, {0, 1, 1}, {2, 2, 0}};

std::vector<DtwOptions> Constraints(int rows, int cols) {
  std::vector<DtwOptions> out(1);
  DtwOptions band;
  band.constraint = DtwConstraint::kSakoeChibaBand;
  for (double radius : {1.0, 3.0}) {
    band.band_radius = radius;
    try {
      MakeDtwWindow(rows, cols, band);
      out.push_back(band);
    } catch (const std::invalid_argument&) {  // Too narrow for this aspect ratio: tested elsewhere.
    }
  }
  DtwOptions itakura;
  itakura.constraint = DtwConstraint::kItakuraParallelogram;
  try {
    MakeDtwWindow(rows, cols, itakura);
    out.push_back(itakura);
  } catch (const std::invalid_argument&) {
  }
  return out;
}

TEST(DtwKernel, PathsAndCostsEqualThePlainReferenceWithTies) {
  unsigned seed = 1000;
  int checked = 0;
  for (auto [rows, cols] : kSizes) {
    for (const DtwStepWeights& w : kWeights) {
      for (DtwOptions options : Constraints(rows, cols)) {
        options.step_weights = w;
        const CostMatrix c = TiedCostMatrix(rows, cols, seed++);
        const DtwWindow window = MakeDtwWindow(rows, cols, options);
        const DtwResult reference = testing::ReferenceDtw(c, w, &window);
        const DtwResult fast = Dtw(c, options);
        const std::string where = std::to_string(rows) + "x" + std::to_string(cols) + " weights " +
                                  std::to_string(w.vertical) + "," + std::to_string(w.horizontal) + "," +
                                  std::to_string(w.diagonal) + " constraint " +
                                  std::to_string(static_cast<int>(options.constraint)) + " radius " +
                                  std::to_string(options.band_radius);
        EXPECT_EQ(fast.total_cost, reference.total_cost) << where;
        EXPECT_EQ(fast.path, reference.path) << where;
        EXPECT_EQ(DtwDistance(c, options).total_cost, reference.total_cost) << where;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);  // The constraint list is not empty for most sizes.
}

TEST(DtwKernel, PathsAndCostsEqualThePlainReferenceOnRandomMatrices) {
  // Real-valued costs: the kernel evaluates the reference's expressions in the reference's order (pred + w c,
  // with the same fused multiply-add where the target has one), so costs agree to the last bit in practice;
  // the tolerance only allows for a compiler that contracts the reference's expression differently.
  constexpr double kCostTolerance = 1e-12;
  unsigned seed = 2000;
  for (auto [rows, cols] : kSizes) {
    for (const DtwStepWeights& w : kWeights) {
      for (DtwOptions options : Constraints(rows, cols)) {
        options.step_weights = w;
        const CostMatrix c = testing::RandomCostMatrix(rows, cols, seed++);
        const DtwWindow window = MakeDtwWindow(rows, cols, options);
        const DtwResult reference = testing::ReferenceDtw(c, w, &window);
        const DtwResult fast = Dtw(c, options);
        EXPECT_NEAR(fast.total_cost, reference.total_cost, kCostTolerance) << rows << "x" << cols;
        EXPECT_EQ(fast.path, reference.path) << rows << "x" << cols;
        // Same kernel without directions: the value must not depend on whether directions are kept.
        EXPECT_EQ(DtwDistance(c, options).total_cost, fast.total_cost) << rows << "x" << cols;
      }
    }
  }
}

TEST(DtwKernel, IrregularWindowsMatchTheReference) {
  // DtwInWindow on random connected windows with ragged edges (the multiscale corridor's shape): strips whose
  // rows share few or no columns take the row-by-row ends of the kernel.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 1 + trial % 23, cols = 1 + (trial * 7) % 31;
    DtwWindow window = FullDtwWindow(rows, cols);
    std::uniform_int_distribution<int> step(0, 3);
    for (int i = 0; i < rows; ++i) {
      const int prev_last = i > 0 ? window.last[i - 1] : 0, prev_first = i > 0 ? window.first[i - 1] : 0;
      window.last[i] = i == rows - 1 ? cols - 1 : std::min(cols - 1, prev_last + step(rng));
      window.first[i] = i == 0 ? 0 : std::min({prev_first + step(rng), prev_last + 1, window.last[i]});
    }
    std::vector<double> banded;
    const CostMatrix c = TiedCostMatrix(rows, cols, 3000 + trial);
    for (int i = 0; i < rows; ++i) {
      for (int j = window.first[i]; j <= window.last[i]; ++j) banded.push_back(c(i, j));
    }
    for (const DtwStepWeights& w : kWeights) {
      const DtwResult reference = testing::ReferenceDtw(c, w, &window);
      const DtwResult fast = DtwInWindow(window, banded, w);
      EXPECT_EQ(fast.total_cost, reference.total_cost) << "trial " << trial;
      EXPECT_EQ(fast.path, reference.path) << "trial " << trial;
    }
  }
}

// The plain subsequence DTW: first row free, then the textbook recursion and backtrack (dtw_reference.h's
// rules), stopping at row 0.
void ReferenceSubsequence(const CostMatrix& c, const DtwStepWeights& w, Eigen::VectorXd* delta,
                          std::vector<DtwPath>* path_to_end) {
  const int m = static_cast<int>(c.rows()), n = static_cast<int>(c.cols());
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d(m, n);
  for (int j = 0; j < n; ++j) d(0, j) = c(0, j);
  for (int i = 1; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      double best = d(i - 1, j) + w.vertical * c(i, j);
      if (j > 0)
        best = std::min({best, d(i - 1, j - 1) + w.diagonal * c(i, j), d(i, j - 1) + w.horizontal * c(i, j)});
      d(i, j) = best;
    }
  }
  *delta = d.row(m - 1).transpose();
  path_to_end->clear();
  for (int end = 0; end < n; ++end) {
    DtwPath path;
    int i = m - 1, j = end;
    path.push_back({i, j});
    while (i > 0) {
      const double diag = j > 0 ? d(i - 1, j - 1) + w.diagonal * c(i, j) : inf;
      const double vert = d(i - 1, j) + w.vertical * c(i, j);
      const double hor = j > 0 ? d(i, j - 1) + w.horizontal * c(i, j) : inf;
      if (diag <= vert && diag <= hor) {
        --i, --j;
      } else if (vert <= hor) {
        --i;
      } else {
        --j;
      }
      path.push_back({i, j});
    }
    path_to_end->push_back(DtwPath(path.rbegin(), path.rend()));
  }
}

TEST(DtwKernel, SubsequenceMatchingFunctionAndPathsEqualThePlainReference) {
  unsigned seed = 4000;
  for (auto [rows, cols] : {std::pair{1, 9}, {2, 11}, {5, 30}, {8, 40}, {11, 57}}) {
    for (const DtwStepWeights& w : kWeights) {
      const CostMatrix c = TiedCostMatrix(rows, cols, seed++);
      Eigen::VectorXd delta;
      std::vector<DtwPath> paths;
      ReferenceSubsequence(c, w, &delta, &paths);
      SubsequenceDtwOptions options;
      options.step_weights = w;
      options.num_matches = cols;  // As many as fit: each one's path is checked.
      const SubsequenceDtwResult r = SubsequenceDtw(c, options);
      for (int j = 0; j < cols; ++j) EXPECT_EQ(r.matching_function[j], delta[j]) << rows << "x" << cols;
      ASSERT_FALSE(r.matches.empty());
      for (const SubsequenceMatch& match : r.matches) {
        EXPECT_EQ(match.path, paths[match.end]) << rows << "x" << cols << " end " << match.end;
        EXPECT_EQ(match.cost, delta[match.end]);
      }
    }
  }
}

TEST(DtwKernel, LinearMemoryCostEqualsTheFullDtwWithTiesAndBands) {
  // With ties the linear-memory path may be another optimal path (dtw_linear_memory.h), but its cost is the
  // optimum: exact here, since integer costs make every sum exact.
  LinearMemoryDtwOptions small;
  small.base_case_cells = 20;  // Deep recursion: many forward sweeps over sub-ranges of rows and columns.
  small.chunk_rows = 3;        // Chunks not aligned with the four-row strips.
  unsigned seed = 5000;
  for (auto [rows, cols] : {std::pair{1, 9}, {9, 1}, {13, 29}, {40, 33}}) {
    for (const DtwStepWeights& w : kWeights) {
      for (DtwOptions options : Constraints(rows, cols)) {
        options.step_weights = w;
        const CostMatrix c = TiedCostMatrix(rows, cols, seed++);
        const DtwResult linear = DtwLinearMemory(*MakeMatrixCost(c), options, small);
        EXPECT_EQ(linear.total_cost, Dtw(c, options).total_cost) << rows << "x" << cols;
        EXPECT_TRUE(IsWarpingPath(linear.path, rows, cols));
        EXPECT_EQ(PathCost(c, linear.path, w), linear.total_cost);
      }
    }
  }
}

TEST(DtwKernel, NonFiniteCostsInsideTheWindowAreRejected) {
  DtwOptions band;
  band.constraint = DtwConstraint::kSakoeChibaBand;
  band.band_radius = 2;
  for (auto [i, j] : {std::pair{0, 0}, {0, 2}, {5, 5}, {7, 5}, {9, 11}, {11, 11}, {3, 10}, {10, 0}}) {
    const bool in_band = std::abs(i - j) <= 2;
    for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      CostMatrix c = CostMatrix::Ones(12, 12);
      c(i, j) = bad;
      EXPECT_THROW(Dtw(c), std::invalid_argument) << i << "," << j;
      EXPECT_THROW(DtwDistance(c), std::invalid_argument) << i << "," << j;
      EXPECT_THROW(SubsequenceDtw(c), std::invalid_argument) << i << "," << j;
      if (in_band) {
        EXPECT_THROW(Dtw(c, band), std::invalid_argument) << i << "," << j;
        EXPECT_THROW(DtwDistance(c, band), std::invalid_argument) << i << "," << j;
      } else {  // Never read: the band's result is that of the finite matrix.
        EXPECT_EQ(Dtw(c, band).total_cost, 12) << i << "," << j;
        EXPECT_EQ(DtwDistance(c, band).total_cost, 12) << i << "," << j;
      }
    }
  }
}

TEST(DtwKernel, DirectionsArePackedTwoBitsPerCell) {
  // One row of five cells (columns 0..4, costs 1): the first four take the vector path, the fifth the scalar
  // tail. Shifted layout: prev[j] = D(i-1, j-1), prev[j+1] = D(i-1, j), cur[j] = D(i, j-1).
  const DtwStepWeights unit;
  const double c[5] = {1, 1, 1, 1, 1};
  std::uint8_t row[2] = {0xff, 0xff};
  {
    // Diagonal and vertical tie everywhere (1 + 0), horizontal is worse: the diagonal wins every cell.
    const double prev[6] = {0, 0, 0, 0, 0, 0};
    const double cur[5] = {internal::kInfinity, 1, 1, 1, 1};
    internal::DtwDirections(c, prev, cur, 0, 4, unit, row);
    EXPECT_EQ(row[0], 0);
    EXPECT_EQ(row[1], 0);
  }
  {
    // Cell 2: vertical 0 beats diagonal 6 and horizontal 2. Cell 4: horizontal -2 beats diagonal 1 and
    // vertical 10. The others: diagonal.
    const double prev[6] = {0, 0, 5, -1, 0, 9};
    const double cur[5] = {internal::kInfinity, 1, 1, 0, -3};
    internal::DtwDirections(c, prev, cur, 0, 4, unit, row);
    EXPECT_EQ(row[0], internal::kFromVertical << 4);
    EXPECT_EQ(row[1], internal::kFromHorizontal);
    EXPECT_EQ(internal::DirOfCell(row, 0, 2), internal::kFromVertical);
    EXPECT_EQ(internal::DirOfCell(row, 0, 4), internal::kFromHorizontal);
    EXPECT_EQ(internal::DirOfCell(row, 0, 3), internal::kFromDiagonal);
  }
}

}  // namespace
}  // namespace mocap
