// similarity/all_pairs.h — DTW distances between every pair of clips of a database, and the split of the pairs
// between processes by their work (`mocap allpairs`, on one machine or under mpirun).
//
// The distance of a pair is DTW's total cost over M + N (dtw.h's cost_per_frame_sum) on the cost matrix of
// cost_matrix.h. A pair's work is its number of cells M x N; ScheduleAllPairs gives each part a share of the
// pairs, largest first to the part with the least work so far (the longest-processing-time rule: no part ends
// with more than 4/3 of the optimum's largest share).
#pragma once

#include <cstdint>
#include <vector>

#include "similarity/cost_matrix.h"

namespace mocap {

struct ClipPair {
  int a = 0, b = 0;  // a < b.
  std::int64_t cells = 0;
};

// Every pair a < b of clips with these frame counts, in order (0,1), (0,2), ..., (n-2,n-1).
std::vector<ClipPair> AllClipPairs(const std::vector<int>& num_frames);

// The pairs of each part (indices into pairs, ascending). Throws std::invalid_argument for parts < 1.
std::vector<std::vector<int>> ScheduleAllPairs(const std::vector<ClipPair>& pairs, int parts);

// The distances of the given pairs (indices into pairs), written into the symmetric n x n matrix (row-major,
// both triangles; the diagonal is left as it is), on up to max_threads threads (0: all).
void ComputePairDistances(const std::vector<PoseFeatures>& clips, const std::vector<ClipPair>& pairs,
                          const std::vector<int>& which, const CostOptions& options,
                          std::vector<double>& matrix, int max_threads = 0);

}  // namespace mocap
