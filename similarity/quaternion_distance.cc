#include "similarity/quaternion_distance.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "similarity/pose_features.h"

namespace mocap {

Eigen::VectorXd QuaternionDistanceWeights(const PoseFeatures& features, const Eigen::VectorXd& joint_weights,
                                          const QuaternionDistanceOptions& options) {
  MOCAP_CHECK(joint_weights.size() == features.NumJoints(),
              joint_weights.size() << " joint weights for " << features.NumJoints() << " joints");
  Eigen::VectorXd w = joint_weights;
  if (!options.include_root) w[0] = 0;
  for (int j = 0; j < features.NumJoints() && j < static_cast<int>(features.rotates.size()); ++j) {
    if (!features.rotates[j]) w[j] = 0;
  }
  const double sum = w.sum();
  MOCAP_CHECK(sum > 0, "d^q: every joint weight is zero (the root is excluded unless include_root)");
  return w / sum;
}

double QuaternionDistance(const PoseFeatures& a, int m, const PoseFeatures& b, int n,
                          const Eigen::VectorXd& weights, const QuaternionDistanceOptions& options) {
  MOCAP_CHECK(a.NumJoints() == b.NumJoints() && weights.size() == a.NumJoints(), "joint counts differ");
  MOCAP_CHECK(m >= 0 && m < a.NumFrames() && n >= 0 && n < b.NumFrames(), "frame pair out of range");
  double sum = 0;
  for (int j = 0; j < a.NumJoints(); ++j) {
    double dot = 0;
    for (int c = 0; c < 4; ++c) dot += a.rotations_wxyz(m, 4 * j + c) * b.rotations_wxyz(n, 4 * j + c);
    dot = std::min(1.0, std::abs(dot));
    sum += weights[j] * (options.geodesic ? std::acos(dot) * (2 / std::numbers::pi) : dot);
  }
  return options.geodesic ? sum : 1 - sum;
}

namespace {

constexpr int kRowsPerPass = 4;
constexpr int kTile = 256;  // B frames per tile: 4 accumulators x 256 doubles = 8 KiB, in L1.

}  // namespace

void QuaternionDistanceBlock(const PoseFeatures& a, const PoseFeatures& b, const Eigen::VectorXd& weights,
                             const QuaternionDistanceOptions& options, int i0, int i1, int j0, int j1,
                             double* out, Eigen::Index stride) {
  MOCAP_CHECK(a.NumJoints() == b.NumJoints() && weights.size() == a.NumJoints(), "joint counts differ");
  MOCAP_CHECK(0 <= i0 && i0 <= i1 && i1 <= a.NumFrames() && 0 <= j0 && j0 <= j1 && j1 <= b.NumFrames(),
              "block out of range");
  std::vector<int> active;
  for (int j = 0; j < a.NumJoints(); ++j) {
    if (weights[j] != 0) active.push_back(j);
  }
  const double* bq = b.rotations_wxyz.data();
  const Eigen::Index bs = b.rotations_wxyz.rows();  // Column stride of B's rotations.
  alignas(64) double acc[kRowsPerPass][kTile];
  for (int n0 = j0; n0 < j1; n0 += kTile) {
    const int width = std::min(kTile, j1 - n0);
    for (int m0 = i0; m0 < i1; m0 += kRowsPerPass) {
      const int rows = std::min(kRowsPerPass, i1 - m0);
      for (int r = 0; r < kRowsPerPass; ++r) std::fill(acc[r], acc[r] + width, 0.0);
      for (int j : active) {
        const double w = weights[j];
        const double* b0 = bq + (4 * j + 0) * bs + n0;
        const double* b1 = bq + (4 * j + 1) * bs + n0;
        const double* b2 = bq + (4 * j + 2) * bs + n0;
        const double* b3 = bq + (4 * j + 3) * bs + n0;
        double q[kRowsPerPass][4];
        for (int r = 0; r < kRowsPerPass; ++r) {
          const int m = std::min(m0 + r, i1 - 1);  // Pad a short last pass by repeating its last row.
          for (int c = 0; c < 4; ++c) q[r][c] = a.rotations_wxyz(m, 4 * j + c);
        }
        if (options.geodesic) {
          for (int r = 0; r < rows; ++r) {
            for (int t = 0; t < width; ++t) {
              const double dot =
                  std::abs(q[r][0] * b0[t] + q[r][1] * b1[t] + q[r][2] * b2[t] + q[r][3] * b3[t]);
              acc[r][t] += w * std::acos(std::min(1.0, dot));
            }
          }
          continue;
        }
        double* __restrict a0 = acc[0];
        double* __restrict a1 = acc[1];
        double* __restrict a2 = acc[2];
        double* __restrict a3 = acc[3];
#pragma GCC ivdep
        for (int t = 0; t < width; ++t) {
          const double x0 = b0[t], x1 = b1[t], x2 = b2[t], x3 = b3[t];
          a0[t] += w * std::abs(q[0][0] * x0 + q[0][1] * x1 + q[0][2] * x2 + q[0][3] * x3);
          a1[t] += w * std::abs(q[1][0] * x0 + q[1][1] * x1 + q[1][2] * x2 + q[1][3] * x3);
          a2[t] += w * std::abs(q[2][0] * x0 + q[2][1] * x1 + q[2][2] * x2 + q[2][3] * x3);
          a3[t] += w * std::abs(q[3][0] * x0 + q[3][1] * x1 + q[3][2] * x2 + q[3][3] * x3);
        }
      }
      for (int r = 0; r < rows; ++r) {
        double* row = out + (m0 - i0 + r) * stride + (n0 - j0);
        if (options.geodesic) {
          for (int t = 0; t < width; ++t) row[t] = acc[r][t] * (2 / std::numbers::pi);
        } else {
          for (int t = 0; t < width; ++t) row[t] = 1 - acc[r][t];
        }
      }
    }
  }
}

}  // namespace mocap
