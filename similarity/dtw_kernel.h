// similarity/dtw_kernel.h — the DTW row recursion shared by dtw.cc, dtw_linear_memory.cc and
// subsequence_dtw.cc (internal; see dtw.h for the definitions and the tie-break).
//
// Rows of accumulated cost are stored shifted by one: acc[j + 1] = D(i, j), so acc[0] stands for the column
// left of column 0 and is always +inf.
#pragma once

#include <cstdint>
#include <limits>

#include "similarity/dtw.h"

namespace mocap::internal {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
inline constexpr std::uint8_t kFromDiagonal = 0, kFromVertical = 1, kFromHorizontal = 2, kStart = 4;

// Row i over columns [lo, hi]. c[j] = cost(i, j) (absolute column index). prev holds row i-1 (shifted), +inf
// at every index in [lo, hi + 1] outside row i-1's range. Writes cur[lo .. hi + 1] (cur[lo] = +inf) and, when
// dir is not null, dir[j - lo]: bit 0 set when the vertical step beat the diagonal one, bit 1 set when the
// horizontal step beat both (so 0 = diagonal, 1 = vertical, 2 or 3 = horizontal). One pass, branch-free: the
// only serial dependency is D(i, j-1) -> D(i, j) through one add and one min.
inline void DtwRow(const double* __restrict c, const double* __restrict prev, double* __restrict cur, int lo,
                   int hi, const DtwStepWeights& w, std::uint8_t* __restrict dir) {
  const double wd = w.diagonal, wv = w.vertical, wh = w.horizontal;
  cur[lo] = kInfinity;
  double left = kInfinity;
  if (dir) {
    for (int j = lo; j <= hi; ++j) {
      const double cj = c[j];
      const double diag = prev[j] + wd * cj, vert = prev[j + 1] + wv * cj, h = left + wh * cj;
      const bool take_vert = vert < diag;  // Diagonal on ties.
      const double t = take_vert ? vert : diag;
      const bool take_h = h < t;  // Horizontal only when strictly better.
      left = take_h ? h : t;
      cur[j + 1] = left;
      dir[j - lo] = static_cast<std::uint8_t>(take_vert | (take_h << 1));
    }
  } else {
    for (int j = lo; j <= hi; ++j) {
      const double cj = c[j];
      const double diag = prev[j] + wd * cj, vert = prev[j + 1] + wv * cj, h = left + wh * cj;
      const double t = vert < diag ? vert : diag;
      left = h < t ? h : t;
      cur[j + 1] = left;
    }
  }
}

// The first row of a (sub)problem whose path starts at (i, lo) with accumulated cost `start`: only horizontal
// steps. Same layout as DtwRow.
inline void DtwFirstRow(const double* c, double* cur, int lo, int hi, const DtwStepWeights& w, double start,
                        std::uint8_t* dir) {
  cur[lo] = kInfinity;
  cur[lo + 1] = start;
  if (dir) dir[0] = kStart;
  for (int j = lo + 1; j <= hi; ++j) {
    cur[j + 1] = cur[j] + w.horizontal * c[j];
    if (dir) dir[j - lo] = kFromHorizontal;
  }
}

// Walks the directions back from (end_i, end_j) to the start cell; dir_of(i, j) returns the stored byte.
template <typename DirOf>
DtwPath Backtrack(int end_i, int end_j, DirOf dir_of) {
  DtwPath path;
  int i = end_i, j = end_j;
  while (true) {
    path.push_back({i, j});
    const std::uint8_t d = dir_of(i, j);
    if (d == kStart) break;
    if (d & kFromHorizontal) {
      --j;
    } else if (d & kFromVertical) {
      --i;
    } else {
      --i;
      --j;
    }
  }
  return {path.rbegin(), path.rend()};
}

}  // namespace mocap::internal
