// similarity/dtw_kernel.h — the DTW recursion shared by dtw.cc, dtw_linear_memory.cc and subsequence_dtw.cc
// (internal; see dtw.h for the definitions and the tie-break).
//
// Rows of accumulated cost are stored shifted by one: acc[j + 1] = D(i, j), so acc[lo] stands for the column
// left of a row's first column and is always +inf.
//
// Why rows are computed four at a time. Along one row the recursion is a serial chain: D(i, j) needs
// D(i, j-1) through an add (or, with step weights, a fused multiply-add) and a min, whatever the core's
// width, so a row-at-a-time loop runs at one cell per chain latency (measured 1.4 ns for add + min, 2.4 ns
// for fused multiply-add + min: 7e8 and 4e8 cells/s, docs/BENCHMARKS.md). Cells (i, j) and (i+1, j-1) are
// independent (they lie on one anti-diagonal), so a strip of four rows swept column by column has four chains
// in flight: row i+1's cell j uses row i's cell j (just computed, still in a register) as its vertical
// predecessor, and the out-of-order core overlaps the rows like a wavefront. The strip is throughput-bound
// instead of latency-bound, and the three inner rows are never reloaded from memory.
//
// Bit-identity with the textbook loop. Every cell evaluates the same expressions as the plain recursion
// (pred + w c for each step, strict comparisons with the documented tie-break), so costs and paths are equal
// bit for bit. With unit step weights the products are skipped (1 * c == c exactly), and the distance-only
// kernel adds the cost once after the min: rounding is monotone, so min(fl(a + c), fl(b + c)) equals
// fl(min(a, b) + c) and the value is unchanged (directions still compare the rounded sums, since two
// different predecessors can round to the same sum and then the tie-break decides).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#ifdef __AVX2__
#include <immintrin.h>
#endif

#include "similarity/dtw.h"

namespace mocap::internal {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Directions, two bits per cell, four cells per byte: a row of window cells [lo, hi] takes DirBytes(hi - lo +
// 1) bytes, cell j in byte (j - lo) / 4 at bits 2 ((j - lo) % 4). 3 marks the path's start cell.
inline constexpr std::uint8_t kFromDiagonal = 0, kFromVertical = 1, kFromHorizontal = 2, kStart = 3;
inline constexpr std::int64_t DirBytes(std::int64_t cells) { return (cells + 3) / 4; }
inline std::uint8_t DirOfCell(const std::uint8_t* row, int lo, int j) {
  return (row[(j - lo) >> 2] >> (2 * ((j - lo) & 3))) & 3;
}

// pred + w c, rounded once where the target has FMA (the same instruction the compiler emits for the plain
// expression under -march=x86-64-v3), so the scalar and vector paths below agree bit for bit.
inline double MulAdd(double w, double c, double pred) {
#ifdef __FMA__
  return std::fma(w, c, pred);
#else
  return pred + w * c;
#endif
}

// One cell's accumulated cost from its predecessors' (diagonal, vertical = same column of the row above,
// horizontal = left) and its cost c. Branch-free (two min instructions).
template <bool kUnitWeights>
inline double DtwCell(double c, double diag_acc, double up_acc, double left_acc, const DtwStepWeights& w) {
  if constexpr (kUnitWeights) {
    const double m = up_acc < diag_acc ? up_acc : diag_acc;
    return c + (left_acc < m ? left_acc : m);
  } else {
    const double diag = MulAdd(w.diagonal, c, diag_acc), vert = MulAdd(w.vertical, c, up_acc),
                 h = MulAdd(w.horizontal, c, left_acc);
    const double t = vert < diag ? vert : diag;
    return h < t ? h : t;
  }
}

inline bool HasUnitWeights(const DtwStepWeights& w) {
  return w.vertical == 1 && w.horizontal == 1 && w.diagonal == 1;
}

// Columns [a, b] of one row, serially; the value left of column a is read from cur[a].
template <bool kUnitWeights>
inline void DtwSegment(const double* __restrict c, const double* __restrict prev, double* __restrict cur,
                       int a, int b, const DtwStepWeights& w) {
  double left = cur[a];
  for (int j = a; j <= b; ++j) {
    left = DtwCell<kUnitWeights>(c[j], prev[j], prev[j + 1], left, w);
    cur[j + 1] = left;
  }
}

// The directions of row i over [lo, hi] once rows i-1 (prev) and i (cur) are known, packed into dir (the
// row's bytes, layout above): kFromVertical when the vertical step beat the diagonal one, kFromHorizontal
// when the horizontal step beat both, else kFromDiagonal, from the same rounded sums as the recursion. The
// cells are independent, so this runs four at a time (AVX2) off the serial chain: recomputing the three sums
// costs less than carrying the comparisons through the latency-bound recursion.
inline void DtwDirections(const double* __restrict c, const double* __restrict prev,
                          const double* __restrict cur, int lo, int hi, const DtwStepWeights& w,
                          std::uint8_t* __restrict dir) {
  int j = lo;
#ifdef __AVX2__
  // kPack[vertical_mask | horizontal_mask << 4]: the byte of four cells.
  static constexpr auto kPack = [] {
    std::array<std::uint8_t, 256> t{};
    for (unsigned m = 0; m < 256; ++m) {
      for (unsigned k = 0; k < 4; ++k) {
        const unsigned code = ((m >> (k + 4)) & 1u) ? kFromHorizontal : ((m >> k) & 1u);
        t[m] = static_cast<std::uint8_t>(t[m] | (code << (2 * k)));
      }
    }
    return t;
  }();
  const __m256d wd = _mm256_set1_pd(w.diagonal), wv = _mm256_set1_pd(w.vertical),
                wh = _mm256_set1_pd(w.horizontal);
  for (; j + 3 <= hi; j += 4) {
    const __m256d cj = _mm256_loadu_pd(c + j);
#ifdef __FMA__
    const __m256d diag = _mm256_fmadd_pd(wd, cj, _mm256_loadu_pd(prev + j));
    const __m256d vert = _mm256_fmadd_pd(wv, cj, _mm256_loadu_pd(prev + j + 1));
    const __m256d h = _mm256_fmadd_pd(wh, cj, _mm256_loadu_pd(cur + j));
#else
    const __m256d diag = _mm256_add_pd(_mm256_loadu_pd(prev + j), _mm256_mul_pd(wd, cj));
    const __m256d vert = _mm256_add_pd(_mm256_loadu_pd(prev + j + 1), _mm256_mul_pd(wv, cj));
    const __m256d h = _mm256_add_pd(_mm256_loadu_pd(cur + j), _mm256_mul_pd(wh, cj));
#endif
    const __m256d take_vert = _mm256_cmp_pd(vert, diag, _CMP_LT_OQ);
    const __m256d t = _mm256_min_pd(vert, diag);  // vert < diag ? vert : diag, lane by lane.
    const __m256d take_h = _mm256_cmp_pd(h, t, _CMP_LT_OQ);
    dir[(j - lo) >> 2] =
        kPack[static_cast<unsigned>(_mm256_movemask_pd(take_vert) | (_mm256_movemask_pd(take_h) << 4))];
  }
#endif
  unsigned byte = 0;
  for (; j <= hi; ++j) {
    const double diag = MulAdd(w.diagonal, c[j], prev[j]), vert = MulAdd(w.vertical, c[j], prev[j + 1]),
                 h = MulAdd(w.horizontal, c[j], cur[j]);
    const bool take_vert = vert < diag;  // Diagonal on ties.
    const double t = take_vert ? vert : diag;
    const unsigned code = h < t ? kFromHorizontal : take_vert;  // Horizontal only when strictly better.
    byte |= code << (2 * ((j - lo) & 3));
    if (((j - lo) & 3) == 3 || j == hi) {
      dir[(j - lo) >> 2] = static_cast<std::uint8_t>(byte);
      byte = 0;
    }
  }
}

// True when c[lo..hi] are all finite: the exponent bits of a double are all ones exactly for +-inf and NaN.
// Integer operations, so the compiler vectorises it; run on rows the kernel has just read (cache-hot), it
// costs a fraction of a separate pass over the matrix.
inline bool AllFinite(const double* c, std::int64_t lo, std::int64_t hi) {
  constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
  std::uint64_t bad = 0;
  for (std::int64_t j = lo; j <= hi; ++j) {
    std::uint64_t bits;
    std::memcpy(&bits, c + j, sizeof bits);
    bad |= static_cast<std::uint64_t>((bits & kExponent) == kExponent);
  }
  return bad == 0;
}

// One row of a strip: costs c[j] = cost(i, j), output cur (shifted layout), columns [lo, hi], the row's
// direction bytes dir (layout above; null for none).
struct DtwStripRow {
  const double* c = nullptr;
  double* cur = nullptr;
  int lo = 0, hi = -1;
  std::uint8_t* dir = nullptr;
};

// R consecutive rows below `prev` (the row above the strip, columns up to prev_hi, shifted layout). Row
// ranges must be non-decreasing at both ends (a DTW window's are) and each must overlap or touch its
// predecessor's. Writes +inf into each predecessor's buffer beyond its range as far as the next row reads.
// Columns common to all R rows are swept together (the interleaved kernel described above); the ragged ends
// of a band are done row by row, before (left ends) and after (right ends), which respects every
// dependency. Then the rows' directions, where asked for.
template <int R, bool kUnitWeights>
inline void DtwStrip(double* prev, int prev_hi, const std::array<DtwStripRow, R>& rows,
                     const DtwStepWeights& w) {
  {
    double* above = prev;
    int above_hi = prev_hi;
    for (int k = 0; k < R; ++k) {
      for (int j = above_hi + 2; j <= rows[k].hi + 1; ++j) above[j] = kInfinity;
      rows[k].cur[rows[k].lo] = kInfinity;
      above = rows[k].cur;
      above_hi = rows[k].hi;
    }
  }
  const int common_lo = rows[R - 1].lo, common_hi = rows[0].hi;
  const double* above = prev;
  for (int k = 0; k < R; ++k) {  // Left ends.
    const DtwStripRow& r = rows[k];
    DtwSegment<kUnitWeights>(r.c, above, r.cur, r.lo, std::min(r.hi, common_lo - 1), w);
    above = r.cur;
  }
  if (common_lo <= common_hi) {
    std::array<double, R> left;
    std::array<const double*, R> c;
    std::array<double*, R> cur;
    for (int k = 0; k < R; ++k) {
      left[k] = rows[k].cur[common_lo];
      c[k] = rows[k].c;
      cur[k] = rows[k].cur;
    }
    for (int j = common_lo; j <= common_hi; ++j) {
      double diag = prev[j], up = prev[j + 1];
#pragma GCC unroll 8
      for (int k = 0; k < R; ++k) {
        const double d = DtwCell<kUnitWeights>(c[k][j], diag, up, left[k], w);
        diag = left[k];  // D(i+k, j-1): the diagonal predecessor of row i+k+1.
        up = d;
        left[k] = d;
        cur[k][j + 1] = d;
      }
    }
  }
  above = prev;
  for (int k = 0; k < R; ++k) {  // Right ends.
    const DtwStripRow& r = rows[k];
    DtwSegment<kUnitWeights>(r.c, above, r.cur, std::max({r.lo, common_lo, common_hi + 1}), r.hi, w);
    above = r.cur;
  }
  above = prev;
  for (int k = 0; k < R; ++k) {
    const DtwStripRow& r = rows[k];
    if (r.dir) DtwDirections(r.c, above, r.cur, r.lo, r.hi, w, r.dir);
    above = r.cur;
  }
}

// Five row buffers in a ring: the row above and up to four rows of a strip.
class DtwRowRing {
 public:
  explicit DtwRowRing(int cols) {
    for (std::vector<double>& row : rows_) row.assign(cols + 1, kInfinity);
  }
  double* Last() { return rows_[last_].data(); }  // The most recent row (set by DtwFirstRow or DtwRows).
  double* Next(int k) { return rows_[(last_ + 1 + k) % 5].data(); }
  double* Previous(int k) { return rows_[(last_ + 5 - k) % 5].data(); }  // k rows before Last(), k <= 4.
  void Advance(int n) { last_ = (last_ + n) % 5; }

 private:
  std::array<std::vector<double>, 5> rows_;
  int last_ = 0;
};

// Rows i_begin..i_end-1 below the ring's last row (row i_begin - 1): lo_of(i), hi_of(i) give a row's columns,
// cost_of(i) a pointer p with p[j] = cost(i, j), dir_of(i) the row's direction bytes (layout above) or null
// for none. Leaves row i_end - 1 as the ring's last row. Returns whether every cost the rows read was
// finite (the results are meaningless otherwise).
template <typename LoOf, typename HiOf, typename CostOf, typename DirOf>
bool DtwRows(int i_begin, int i_end, LoOf lo_of, HiOf hi_of, CostOf cost_of, DirOf dir_of,
             const DtwStepWeights& w, DtwRowRing& ring) {
  bool finite = true;
  auto run = [&]<bool kUnit>() {
    int i = i_begin;
    for (; i + 4 <= i_end; i += 4) {
      std::array<DtwStripRow, 4> rows;
      for (int k = 0; k < 4; ++k)
        rows[k] = {cost_of(i + k), ring.Next(k), lo_of(i + k), hi_of(i + k), dir_of(i + k)};
      DtwStrip<4, kUnit>(ring.Last(), hi_of(i - 1), rows, w);
      for (const DtwStripRow& r : rows) finite &= AllFinite(r.c, r.lo, r.hi);
      ring.Advance(4);
    }
    for (; i < i_end; ++i) {
      const std::array<DtwStripRow, 1> row = {
          DtwStripRow{cost_of(i), ring.Next(0), lo_of(i), hi_of(i), dir_of(i)}};
      DtwStrip<1, kUnit>(ring.Last(), hi_of(i - 1), row, w);
      finite &= AllFinite(row[0].c, row[0].lo, row[0].hi);
      ring.Advance(1);
    }
  };
  if (HasUnitWeights(w)) {
    run.template operator()<true>();
  } else {
    run.template operator()<false>();
  }
  return finite;
}

// The first row of a (sub)problem whose path starts at (i, lo) with accumulated cost `start`: only horizontal
// steps. Same layout as DtwRows; dir (the row's direction bytes) may be null.
inline void DtwFirstRow(const double* c, double* cur, int lo, int hi, const DtwStepWeights& w, double start,
                        std::uint8_t* dir) {
  cur[lo] = kInfinity;
  cur[lo + 1] = start;
  for (int j = lo + 1; j <= hi; ++j) cur[j + 1] = MulAdd(w.horizontal, c[j], cur[j]);
  if (dir) {
    constexpr std::uint8_t kAllHorizontal = 0b10101010;
    std::fill(dir, dir + DirBytes(hi - lo + 1), kAllHorizontal);
    dir[0] = static_cast<std::uint8_t>((kAllHorizontal & ~3u) | kStart);
  }
}

// Walks the directions back from (end_i, end_j) to the start cell; dir_of(i, j) returns the cell's direction
// (DirOfCell).
template <typename DirOf>
DtwPath Backtrack(int end_i, int end_j, DirOf dir_of) {
  DtwPath path;
  int i = end_i, j = end_j;
  while (true) {
    path.push_back({i, j});
    const std::uint8_t d = dir_of(i, j);
    if (d == kStart) break;
    if (d == kFromHorizontal) {
      --j;
    } else if (d == kFromVertical) {
      --i;
    } else {
      --i;
      --j;
    }
  }
  return {path.rbegin(), path.rend()};
}

}  // namespace mocap::internal
