// similarity/subsequence_dtw.h — finding a short query motion inside a long take (Mueller, "Information
// Retrieval for Music and Motion", 4.4): DTW with a free start and a free end on the take's axis.
//
// The cost matrix has the query's frames as rows (M) and the take's as columns (N). The recursion is dtw.h's,
// with the first row D(0, n) = c(0, n) for every n (a match may start anywhere); the matching function
//   Delta(n) = D(M-1, n)
// is the cost of the best match ending at take frame n. Matches are taken greedily: the smallest Delta(n)
// whose backtracked path [start, end] does not overlap a match already taken (ends whose path would overlap
// are skipped), until k matches are found or none is left. The step weights and the tie-break are dtw.h's.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"

namespace mocap {

struct SubsequenceDtwOptions {
  DtwStepWeights step_weights;
  int num_matches = 1;  // k.
  void Check() const;
};

struct SubsequenceMatch {
  int start = 0, end = 0;  // Take frames, inclusive.
  double cost = 0;         // Delta(end).
  double cost_per_path_cell = 0;
  DtwPath path;  // (query frame, take frame), from (0, start) to (M-1, end).
};

struct SubsequenceDtwResult {
  std::vector<SubsequenceMatch> matches;  // Best first; fewer than k when the take has no room for more.
  Eigen::VectorXd matching_function;      // Delta(n), n = 0..N-1.
};

// Throws std::invalid_argument on an empty or non-finite matrix or bad options. Memory: M N / 4 bytes of
// directions (two bits per cell). Rows are swept in strips of four (similarity/dtw_kernel.h): same values and
// paths as the textbook recursion.
SubsequenceDtwResult SubsequenceDtw(const CostMatrix& query_by_take,
                                    const SubsequenceDtwOptions& options = {});

}  // namespace mocap
