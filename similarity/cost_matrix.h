// similarity/cost_matrix.h — matrices of local costs between the frames of two motions (or of one motion with
// itself), computed fast and by the definition.
//
// Layout: C(m, n) is the cost between frame m of A (row) and frame n of B (column), row-major.
//
// Fast d^p (see point_cloud_distance.h for the measure). Every term of A, B and the minimum is a window sum
// of a per-frame or per-frame-pair quantity. Each motion's x and z are first centred on their overall
// weighted mean (d^p is invariant to that, and the minimum is a difference of large sums) and padded with rho
// copies of the first and last frame (the window's edge rule). The three cross terms for all padded frame
// pairs are matrix products with inner dimension about 2J (Eigen's GEMM, double):
//   G1 = [w x, w z] [x', z']^T,  G2 = [w x, w z] [z', -x']^T,  G3 = [w y] [y']^T,
// and their window sums are running sums along the diagonals (C(r, k) += C(r-1, k-1), one subtraction per
// cell), so the cost per cell does not depend on rho. The self terms (sum w (x^2 + z^2), sum w y^2, xbar,
// zbar per window) are per-motion window sums. Work is split into blocks of rows, each an independent GEMM +
// scan, run in parallel with TBB; the result does not depend on the number of threads.
//
// Fast d^q: quaternion_distance.h's blocked kernel over the same row blocks.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "similarity/point_cloud_distance.h"
#include "similarity/pose_features.h"
#include "similarity/quaternion_distance.h"

namespace mocap {

using CostMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

enum class CostMeasure { kQuaternions, kPoints };
const char* CostMeasureName(CostMeasure measure);  // "quat", "points".

struct CostOptions {
  CostMeasure measure = CostMeasure::kQuaternions;
  Eigen::VectorXd joint_weights;  // One per joint, normalised to sum 1; empty: uniform.
  PointCloudDistanceOptions points;
  QuaternionDistanceOptions quaternions;
  int block_rows = 64;   // Rows of A per parallel task.
  bool parallel = true;  // false: one thread (benchmarks of the per-core rate).
  void Check() const;
};

// The local costs of two motions, computed on demand by blocks (for DTW variants that never hold the full
// matrix). Immutable after construction; Block() may be called from several threads.
class LocalCost {
 public:
  virtual ~LocalCost() = default;
  virtual int Rows() const = 0;  // Frames of A.
  virtual int Cols() const = 0;  // Frames of B.
  // Costs of rows [i0, i1) and columns [j0, j1) into out(i - i0, j - j0), row-major with row stride `stride`.
  virtual void Block(int i0, int i1, int j0, int j1, double* out, Eigen::Index stride) const = 0;
};

// The fast evaluator for the chosen measure; a and b must outlive it. Throws std::invalid_argument when the
// joints differ (listing them), a motion is empty, or an option is invalid.
std::unique_ptr<LocalCost> MakeLocalCost(const PoseFeatures& a, const PoseFeatures& b,
                                         const CostOptions& options);
// A LocalCost that reads a stored matrix (the matrix must outlive it).
std::unique_ptr<LocalCost> MakeMatrixCost(const CostMatrix& matrix);

// The full M x N matrix, fast and parallel.
CostMatrix ComputeCostMatrix(const PoseFeatures& a, const PoseFeatures& b, const CostOptions& options);
// A against itself: the upper triangle computed by blocks and mirrored, so exactly symmetric.
CostMatrix ComputeSelfSimilarityMatrix(const PoseFeatures& a, const CostOptions& options);
// The plain reference: every cell by the definition (PointCloudDistance / QuaternionDistance); O(M N rho J).
CostMatrix ComputeCostMatrixBruteForce(const PoseFeatures& a, const PoseFeatures& b,
                                       const CostOptions& options);
// Rows [i0, i1) and columns [j0, j1) of the reference (benchmarks time a sub-block).
CostMatrix ComputeCostBlockBruteForce(const PoseFeatures& a, const PoseFeatures& b,
                                      const CostOptions& options, int i0, int i1, int j0, int j1);

}  // namespace mocap
