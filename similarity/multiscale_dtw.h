// similarity/multiscale_dtw.h — approximate DTW for long takes (Salvador & Chan, "FastDTW", 2007; Mueller et
// al., "Efficient multiscale approaches for audio synchronization", 2006): the path at a coarse time
// resolution, refined level by level inside a corridor around it.
//
// Method. Both motions are subsampled by 2 per level until both have at most coarsest_frames frames, or the
// factor reaches max_factor (d^p's window radius is divided by the same factor, rounded up, so a window spans
// about the same time). The coarsest level is solved with the full DTW (its matrix: M N / factor^2 cells,
// 160 MB for two 72,000-frame takes at factor 16). Each finer level projects the coarser path (a coarse cell
// covers 2 x 2 fine cells), widens it by corridor_radius cells in every direction, evaluates the local costs
// only there and solves the DTW in that window. Cost evaluations and memory are O((M + N) corridor_radius)
// per finer level.
//
// Not exact: the optimal path can leave the corridor. The deviation (cost excess and frame offsets against
// the exact path) is measured in the tests and in `mocap bench similarity` (docs/BENCHMARKS.md).
#pragma once

#include <cstdint>

#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"

namespace mocap {

struct MultiscaleDtwOptions {
  int coarsest_frames = 256;  // Stop subsampling when both motions have at most this many frames,
  // or when the next level would subsample by more than max_factor. A coarse level must still sample every
  // movement cycle several times: subsampled 512 times (10 levels for two 72,000-frame takes), a 1.1 s gait
  // cycle at 120 Hz has no sample left, the coarse path aligns the wrong cycles and no corridor recovers it
  // (measured: cost 3.4 times the optimum). 16 keeps 7.5 Hz of a 120 Hz take.
  int max_factor = 16;
  int corridor_radius = 8;  // Cells added around the projected path, per level (fine frames of that level).
  void Check() const;
};

struct MultiscaleDtwSummary {
  int levels = 0;                    // 1 = no subsampling (the full DTW).
  std::int64_t cells_evaluated = 0;  // Local costs computed over all levels.
};

DtwResult MultiscaleDtw(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& cost_options,
                        const DtwStepWeights& step_weights, const MultiscaleDtwOptions& options = {},
                        MultiscaleDtwSummary* summary = nullptr);

// How far an approximate path is from the exact one, in frames of B per frame of A (via WarpFunction).
struct PathDeviation {
  double mean_abs_frames = 0;
  double max_abs_frames = 0;
};
PathDeviation ComparePaths(const DtwPath& exact, const DtwPath& approximate, int rows);

}  // namespace mocap
